#pragma once
// An environment map (lanes' envmap): radiance at infinity from a lat-long image (see
// lat_long.h for the convention), importance-sampled by pixel luminance · sin θ.

#include <memory>

#include "core/transform.h"
#include "core/vec.h"
#include "io/image_io.h"
#include "render/lights/emitter.h"
#include "render/lights/environment_photon.h"
#include "core/piecewise_constant_2d.h"

namespace lanes {

/// An environment map. Each pixel is a constant-radiance patch of the sphere (nearest lookup,
/// no filtering), which is what makes the sampling density exact: Radiance and Pdf see the same
/// piecewise-constant function. Densities are for this light alone.
class EnvMapLight {
 public:
  /// desc.image must be non-empty, with finite non-negative pixels; desc.to_world a rotation
  /// (LoadEmitter checks both).
  explicit EnvMapLight(const EmitterDesc& desc);

  /// A direction drawn by luminance · sin θ: value = L·scale / pdf. A zero sample at the poles,
  /// where the density is singular.
  LightSample Sample(Vec2 u) const;
  /// Radiance (scale included) seen by a ray escaping in unit world direction d.
  Vec3 Radiance(Vec3 d) const;
  /// Solid-angle density of Sample producing d: p(u, v) / (2π² sin θ).
  float Pdf(Vec3 d) const;
  /// A photon arriving from a direction drawn as in Sample.
  PhotonSample SamplePhoton(Vec2 u_position, Vec2 u_direction, const SceneSphere& sphere) const;

 private:
  EnvironmentDirection SampleDirection(Vec2 u) const;
  Vec3 Pixel(uint32_t col, uint32_t row) const;

  std::shared_ptr<const RgbImage> image_;
  float scale_ = 1.0f;
  Transform to_world_, to_local_;
  PiecewiseConstant2D distribution_;
};

}  // namespace lanes
