#include "render/lights/distant_disk_light.h"

#include <cmath>
#include <limits>

#include "core/frame.h"

namespace lanes {

DistantDiskLight::DistantDiskLight(const EmitterDesc& desc) : radiance_(desc.radiance) {
  axis_ = Normalize(desc.to_world.ApplyVector(Vec3(0.0f, 0.0f, 1.0f)));
  full_sphere_ = desc.theta_a >= 180.0f;
  // 1 − cos θA in double and via sin² (θA/2) so that a tiny sun keeps its precision.
  const double half = 0.5 * double(desc.theta_a) * (M_PI / 180.0);
  const double one_minus_cos = full_sphere_ ? 2.0 : 2.0 * std::sin(half) * std::sin(half);
  cos_theta_a_ = float(1.0 - one_minus_cos);
  pdf_ = float(1.0 / (2.0 * M_PI * one_minus_cos));
  one_minus_cos_ = float(one_minus_cos);
}

Vec3 DistantDiskLight::SampleDirection(Vec2 u) const {
  // Uniform in the cone: cos θ uniform in [cos θA, 1] (PBRT 3rd ed., section 13.6.4).
  const float one_minus_cos = u.x * one_minus_cos_;
  const float cos_theta = 1.0f - one_minus_cos;
  const float sin_theta = std::sqrt(std::fmax(0.0f, one_minus_cos * (2.0f - one_minus_cos)));
  const float phi = 2.0f * kPi * u.y;
  return Normalize(Frame(axis_).ToWorld(Vec3(sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta)));
}

LightSample DistantDiskLight::Sample(Vec2 u) const {
  LightSample out;
  out.wi = SampleDirection(u);
  out.distance = std::numeric_limits<float>::infinity();
  out.pdf = pdf_;
  out.value = radiance_ / pdf_;
  return out;
}

PhotonSample DistantDiskLight::SamplePhoton(Vec2 u_position, Vec2 u_direction, const SceneSphere& sphere) const {
  // The light arrives travelling opposite to the direction a ray looks to see it.
  return EnvironmentPhoton(-SampleDirection(u_direction), radiance_, pdf_, sphere, u_position);
}

}  // namespace lanes
