#include "render/lights/mitsuba_env_map_light.h"

#include <cmath>
#include <limits>

#include "render/lights/lat_long.h"

namespace lanes {
namespace {

/// Mitsuba clamps sin θ to its float epsilon before dividing by it.
constexpr float kMinSinTheta = 5.9604645e-8f;

}  // namespace

MitsubaEnvMapLight::MitsubaEnvMapLight(const EmitterDesc& desc)
    : image_(desc.image), scale_(desc.scale), to_world_(desc.to_world) {
  LANES_CHECK(image_ && image_->width >= 2 && image_->height >= 3);
  LANES_CHECK(Transform::FromMatrix(to_world_.inverse_matrix(), &to_local_));
  const int w = image_->width, h = image_->height;
  half_texel_ = 0.5f / float(w);
  std::vector<float> lum(size_t(w + 1) * h);
  double sum = 0.0;
  float min_lum = std::numeric_limits<float>::infinity();
  for (int r = 0; r < h; ++r)
    for (int c = 0; c <= w; ++c) {
      const float l = Luminance(Grid(c, r));
      lum[size_t(r) * (w + 1) + c] = l;
      if (c < w) sum += l, min_lum = std::fmin(min_lum, l);
    }
  float offset = 0.0f;
  if (desc.mis_compensation) {
    offset = float(sum / (double(w) * h));
    // A (nearly) constant map would lose all its weight: Mitsuba then leaves it alone.
    if (offset - min_lum <= 0.01f * offset) offset = 0.0f;
  }
  const float theta_scale = kPi / float(h - 1);
  for (int r = 0; r < h; ++r) {
    const float sin_theta = std::sin(float(r) * theta_scale);
    for (int c = 0; c <= w; ++c) {
      float& l = lum[size_t(r) * (w + 1) + c];
      l = std::fmax(l - offset, 0.0f) * sin_theta;
    }
  }
  distribution_ = PiecewiseBilinear2D(std::move(lum), w + 1, h);
}

Vec3 MitsubaEnvMapLight::Grid(int col, int row) const {
  const int c = col == image_->width ? 0 : col;
  const float* p = &image_->rgb[(size_t(row) * image_->width + c) * 3];
  return {p[0], p[1], p[2]};
}

Vec3 MitsubaEnvMapLight::RadianceAt(Vec2 uv) const {
  const int w = image_->width, h = image_->height;
  float u = uv.x - half_texel_;
  u -= std::floor(u);
  float v = uv.y - std::floor(uv.y);
  if (uv.y >= 1.0f) v = 1.0f;  // the south pole is the last row, not the first again
  const float x = u * float(w), y = v * float(h - 1);
  const int i = std::min(int(x), w - 1), j = std::min(int(y), h - 2);
  const float fx = x - float(i), fy = y - float(j);
  const Vec3 top = Grid(i, j) * (1.0f - fx) + Grid(i + 1, j) * fx;
  const Vec3 bottom = Grid(i, j + 1) * (1.0f - fx) + Grid(i + 1, j + 1) * fx;
  return (top * (1.0f - fy) + bottom * fy) * scale_;
}

EnvironmentDirection MitsubaEnvMapLight::SampleDirection(Vec2 u) const {
  float pdf_uv = 0.0f;
  Vec2 uv = distribution_.Sample(u, &pdf_uv);
  uv.x += half_texel_;
  EnvironmentDirection out;
  out.world = Normalize(to_world_.ApplyVector(LatLongToDirection(uv)));
  if (!(pdf_uv > 0.0f)) return out;
  const float sin_theta = std::fmax(std::sin(kPi * uv.y), kMinSinTheta);
  out.pdf = pdf_uv / (2.0f * kPi * kPi * sin_theta);
  out.radiance = RadianceAt(uv);
  return out;
}

LightSample MitsubaEnvMapLight::Sample(Vec2 u) const { return EnvironmentLightSample(SampleDirection(u)); }

Vec3 MitsubaEnvMapLight::Radiance(Vec3 d) const {
  return RadianceAt(DirectionToLatLong(Normalize(to_local_.ApplyVector(d))));
}

float MitsubaEnvMapLight::Pdf(Vec3 d) const {
  const Vec3 local = Normalize(to_local_.ApplyVector(d));
  Vec2 uv = DirectionToLatLong(local);
  uv.x -= half_texel_;
  uv.x -= std::floor(uv.x);
  const float sin_theta = std::fmax(std::sqrt(local.x * local.x + local.z * local.z), kMinSinTheta);
  return distribution_.Pdf(uv) / (2.0f * kPi * kPi * sin_theta);
}

PhotonSample MitsubaEnvMapLight::SamplePhoton(Vec2 u_position, Vec2 u_direction, const SceneSphere& sphere) const {
  const EnvironmentDirection d = SampleDirection(u_direction);
  return EnvironmentPhoton(-d.world, d.radiance, d.pdf, sphere, u_position);
}

}  // namespace lanes
