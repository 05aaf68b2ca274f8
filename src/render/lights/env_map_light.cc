#include "render/lights/env_map_light.h"

#include <cmath>
#include <limits>

#include "render/lights/lat_long.h"

namespace lanes {
namespace {

/// sin θ below this is the pole itself: the lat-long Jacobian 1 / sin θ blows up there.
constexpr float kMinSinTheta = 1e-7f;

}  // namespace

EnvMapLight::EnvMapLight(const EmitterDesc& desc) : image_(desc.image), scale_(desc.scale), to_world_(desc.to_world) {
  LANES_CHECK(image_ && image_->width > 0 && image_->height > 0);
  LANES_CHECK(Transform::FromMatrix(to_world_.inverse_matrix(), &to_local_));
  const int w = image_->width, h = image_->height;
  // A pixel's share of the sphere is proportional to sin θ, so the density over the square
  // follows luminance · sin θ (taken at the row's centre, to keep it constant per pixel).
  std::vector<float> weights(size_t(w) * h);
  for (int r = 0; r < h; ++r) {
    const float sin_theta = std::sin(kPi * (float(r) + 0.5f) / float(h));
    for (int c = 0; c < w; ++c) weights[size_t(r) * w + c] = std::fmax(0.0f, Luminance(Pixel(c, r))) * sin_theta;
  }
  distribution_ = PiecewiseConstant2D(weights, w, h);
}

Vec3 EnvMapLight::Pixel(uint32_t col, uint32_t row) const {
  const float* p = &image_->rgb[(size_t(row) * image_->width + col) * 3];
  return {p[0], p[1], p[2]};
}

EnvironmentDirection EnvMapLight::SampleDirection(Vec2 u) const {
  float pdf_uv = 0.0f;
  uint32_t col = 0, row = 0;
  const Vec2 uv = distribution_.Sample(u, &pdf_uv, &col, &row);
  EnvironmentDirection out;
  const Vec3 local = LatLongToDirection(uv);
  out.world = Normalize(to_world_.ApplyVector(local));
  const float sin_theta = std::sin(kPi * uv.y);
  if (!(sin_theta > kMinSinTheta) || !(pdf_uv > 0.0f)) return out;
  out.pdf = pdf_uv / (2.0f * kPi * kPi * sin_theta);
  // The chosen cell's value, not a lookup of the rounded direction, which can land next door.
  out.radiance = Pixel(col, row) * scale_;
  return out;
}

LightSample EnvMapLight::Sample(Vec2 u) const { return EnvironmentLightSample(SampleDirection(u)); }

Vec3 EnvMapLight::Radiance(Vec3 d) const {
  const Vec2 uv = DirectionToLatLong(Normalize(to_local_.ApplyVector(d)));
  const uint32_t col = std::min(uint32_t(uv.x * float(image_->width)), uint32_t(image_->width - 1));
  const uint32_t row = std::min(uint32_t(uv.y * float(image_->height)), uint32_t(image_->height - 1));
  return Pixel(col, row) * scale_;
}

float EnvMapLight::Pdf(Vec3 d) const {
  const Vec2 uv = DirectionToLatLong(Normalize(to_local_.ApplyVector(d)));
  const float sin_theta = std::sin(kPi * uv.y);
  if (!(sin_theta > kMinSinTheta)) return 0.0f;
  // v = 1 (straight down) belongs to the last row.
  const Vec2 clamped(uv.x, std::min(uv.y, std::nextafter(1.0f, 0.0f)));
  return distribution_.Pdf(clamped) / (2.0f * kPi * kPi * sin_theta);
}

PhotonSample EnvMapLight::SamplePhoton(Vec2 u_position, Vec2 u_direction, const SceneSphere& sphere) const {
  const EnvironmentDirection d = SampleDirection(u_direction);
  return EnvironmentPhoton(-d.world, d.radiance, d.pdf, sphere, u_position);
}

}  // namespace lanes
