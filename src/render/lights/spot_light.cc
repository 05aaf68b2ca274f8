#include "render/lights/spot_light.h"

#include <cmath>

#include "render/lights/point_light.h"

namespace lanes {

SpotLight::SpotLight(const EmitterDesc& desc)
    : intensity_(desc.radiance), texture_(desc.texture), to_world_(desc.to_world) {
  LANES_CHECK(Transform::FromMatrix(to_world_.inverse_matrix(), &to_local_));
  position_ = to_world_.ApplyPoint(Vec3(0.0f));
  const double to_radians = M_PI / 180.0;
  cutoff_ = float(double(desc.cutoff_angle) * to_radians);
  beam_ = float(double(desc.beam_width) * to_radians);
  cos_cutoff_ = std::cos(cutoff_);
  cos_beam_ = std::cos(beam_);
  if (cutoff_ > beam_) inv_transition_ = 1.0f / (cutoff_ - beam_);
  uv_factor_ = std::tan(cutoff_);
}

float SpotLight::Falloff(Vec3 local) const {
  const float cos_theta = local.z;
  if (!(cos_theta > cos_cutoff_)) return 0.0f;
  if (cos_theta >= cos_beam_) return 1.0f;
  // Linear in the angle, not its cosine, as Mitsuba 3 defines it.
  return std::fmax(0.0f, (cutoff_ - std::acos(std::fmin(cos_theta, 1.0f))) * inv_transition_);
}

Vec2 SpotLight::TextureUv(Vec3 local) const {
  return {0.5f + 0.5f * local.x / (local.z * uv_factor_), 0.5f + 0.5f * local.y / (local.z * uv_factor_)};
}

Vec3 SpotLight::Intensity(Vec3 local) const {
  const float falloff = Falloff(local);
  // No texture lookup outside the cone, where the uv would be meaningless.
  if (!(falloff > 0.0f)) return Vec3(0.0f);
  Vec3 value = intensity_ * falloff;
  if (texture_) {
    // Mitsuba's v runs down the image, lanes' textures' up it: the flip Scene::Surface and the
    // Mitsuba mesh readers make for surfaces.
    const Vec2 uv = TextureUv(local);
    value = value * texture_->Eval(TexturePoint(Vec2(uv.x, 1.0f - uv.y)));
  }
  return value;
}

LightSample SpotLight::Sample(Vec3 ref_p) const {
  float dist2 = 0.0f;
  LightSample out = TowardPosition(position_, ref_p, &dist2);
  if (dist2 > 0.0f) out.value = Intensity(LocalDirection(-out.wi)) / dist2;
  return out;
}

PhotonSample SpotLight::SamplePhoton(Vec2 u) const {
  // Uniform in the cutoff cone: cos θ uniform in [cos cutoff, 1] (PBRT 3rd ed., 13.6.4).
  const float one_minus_cos_max = 1.0f - cos_cutoff_;
  const float cos_theta = 1.0f - u.x * one_minus_cos_max;
  const float sin_theta = std::sqrt(std::fmax(0.0f, 1.0f - cos_theta * cos_theta));
  const float phi = 2.0f * kPi * u.y;
  const Vec3 local(sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta);
  const float pdf = 1.0f / (2.0f * kPi * one_minus_cos_max);
  PhotonSample out;
  out.origin = position_;
  out.direction = Normalize(to_world_.ApplyVector(local));
  out.power = Intensity(local) / pdf;
  return out;
}

}  // namespace lanes
