#pragma once
// An isotropic point light (Nori's PointLight): `power` is its radiant flux Φ, so its intensity
// is Φ / 4π in every direction.

#include <cmath>

#include "core/vec.h"
#include "render/lights/emitter.h"

namespace lanes {

/// A delta light at `position` seen from ref_p: wi, distance and *dist2 set, value left 0.
inline LightSample TowardPosition(Vec3 position, Vec3 ref_p, float* dist2) {
  LightSample out;
  out.delta = true;
  const Vec3 d = position - ref_p;
  *dist2 = Dot(d, d);
  out.distance = std::sqrt(*dist2);
  out.wi = out.distance > 0.0f ? d / out.distance : Vec3(0.0f, 0.0f, 1.0f);
  return out;
}

/// A point light. Its samples are deltas: there is no density, only the value I / d².
class PointLight {
 public:
  explicit PointLight(const EmitterDesc& desc) : position_(desc.position), power_(desc.power) {}

  /// The direction to the light and the irradiance-carrying value I / d² (zero at d = 0).
  LightSample Sample(Vec3 ref_p) const {
    float dist2 = 0.0f;
    LightSample out = TowardPosition(position_, ref_p, &dist2);
    if (dist2 > 0.0f) out.value = power_ * (0.25f * kInvPi) / dist2;
    return out;
  }

  /// A photon leaving in a uniform direction (Archimedes: z uniform in [−1, 1]) carrying the
  /// whole flux Φ: intensity Φ/4π over the direction's density 1/4π.
  PhotonSample SamplePhoton(Vec2 u) const {
    const float z = 1.0f - 2.0f * u.x;
    const float r = std::sqrt(std::fmax(0.0f, 1.0f - z * z));
    const float phi = 2.0f * kPi * u.y;
    return {position_, Vec3(r * std::cos(phi), r * std::sin(phi), z), power_};
  }

 private:
  Vec3 position_;
  Vec3 power_;
};

}  // namespace lanes
