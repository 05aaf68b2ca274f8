#pragma once
// Radiance arriving from a cone of directions at infinity (the distantdisk of Nori's course
// scenes): a sun of angular radius θA, or with θA = 180° a constant environment.

#include "core/vec.h"
#include "render/lights/emitter.h"
#include "render/lights/environment_photon.h"

namespace lanes {

/// A distant disk. Directions are those a ray travels to see the light: the cone is centred on
/// the world-space image of the local +z axis. Densities are for this light alone.
class DistantDiskLight {
 public:
  /// desc.to_world must be a rotation (LoadEmitter checks); desc.theta_a in (0, 180] degrees.
  explicit DistantDiskLight(const EmitterDesc& desc);

  /// A direction uniform in the cone: value = L / pdf, pdf = 1 / (2π(1 − cos θA)).
  LightSample Sample(Vec2 u) const;
  /// Radiance seen by a ray escaping in unit direction d.
  Vec3 Radiance(Vec3 d) const { return Inside(d) ? radiance_ : Vec3(0.0f); }
  /// Density of Sample producing d.
  float Pdf(Vec3 d) const { return Inside(d) ? pdf_ : 0.0f; }
  /// A photon arriving from a uniform direction of the cone.
  PhotonSample SamplePhoton(Vec2 u_position, Vec2 u_direction, const SceneSphere& sphere) const;

 private:
  bool Inside(Vec3 d) const { return full_sphere_ || Dot(d, axis_) >= cos_theta_a_; }
  Vec3 SampleDirection(Vec2 u) const;

  Vec3 radiance_;
  Vec3 axis_;
  float cos_theta_a_ = -1.0f;
  float one_minus_cos_ = 2.0f;  // 1 − cos θA, kept separately for precision at small θA
  float pdf_ = 0.0f;
  // θA = 180° must accept every direction even when rounding puts Dot(d, axis) just below −1.
  bool full_sphere_ = false;
};

}  // namespace lanes
