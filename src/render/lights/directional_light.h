#pragma once
// Mitsuba 3's directional emitter: irradiance E arriving from one direction at infinity (a
// delta direction). Photons leave a disk as wide as the scene's bounding sphere.

#include <limits>

#include "core/vec.h"
#include "render/lights/emitter.h"
#include "render/lights/environment_photon.h"

namespace lanes {

/// A directional light. Its samples are deltas: wi = −direction, value = E, no density.
class DirectionalLight {
 public:
  /// desc.direction: the unit direction the light travels; desc.radiance: the irradiance E on
  /// a surface facing it.
  explicit DirectionalLight(const EmitterDesc& desc) : direction_(Normalize(desc.direction)), irradiance_(desc.radiance) {}

  /// The delta sample seen from anywhere: wi against the light's travel, at infinity.
  LightSample Sample() const {
    LightSample out;
    out.delta = true;
    out.wi = -direction_;
    out.distance = std::numeric_limits<float>::infinity();
    out.value = irradiance_;
    return out;
  }

  /// A photon along the light's direction from a uniform point of the disk of radius R
  /// perpendicular to it, carrying E·πR² (the flux through the disk).
  PhotonSample SamplePhoton(Vec2 u_position, const SceneSphere& sphere) const {
    return EnvironmentPhoton(direction_, irradiance_, 1.0f, sphere, u_position);
  }

  /// The unit direction the light travels.
  Vec3 direction() const { return direction_; }

 private:
  Vec3 direction_;
  Vec3 irradiance_;
};

}  // namespace lanes
