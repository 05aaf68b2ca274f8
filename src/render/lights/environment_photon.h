#pragma once
// Lights at infinity: their light samples, and their photons. Radiance arriving from direction
// ω crosses the scene's bounding sphere through a disk of radius R perpendicular to ω, so a
// photon starts on that disk, placed outside the sphere, and carries L(ω)·πR² / p(ω) (PBRT
// 3rd ed., section 16.1.2: the infinite area light's Sample_Le).

#include <cmath>
#include <limits>

#include "core/frame.h"
#include "core/warp.h"
#include "render/lights/emitter.h"

namespace lanes {

/// The sphere photons from environment emitters are aimed at.
struct SceneSphere {
  Vec3 center{0.0f};
  float radius = 1.0f;
};

/// A direction an environment light chose: where a ray looks to see it, the radiance seen
/// there, and the solid-angle density (0 when unusable).
struct EnvironmentDirection {
  Vec3 world;
  Vec3 radiance;
  float pdf = 0.0f;
};

/// The light sample of such a direction: at infinity, value = radiance / pdf (0 if pdf is).
inline LightSample EnvironmentLightSample(const EnvironmentDirection& d) {
  LightSample out;
  out.wi = d.world;
  out.distance = std::numeric_limits<float>::infinity();
  out.pdf = d.pdf;
  if (d.pdf > 0.0f) out.value = d.radiance / d.pdf;
  return out;
}

/// A photon travelling in unit direction `direction` (toward the scene), from a uniform point
/// of the disk perpendicular to it; power = radiance·πR² / pdf_direction (0 if the pdf is).
inline PhotonSample EnvironmentPhoton(Vec3 direction, Vec3 radiance, float pdf_direction, const SceneSphere& sphere,
                                      Vec2 u_disk) {
  const Frame frame(direction);
  const Vec2 disk = SquareToUniformDisk(u_disk);
  PhotonSample out;
  out.direction = direction;
  // Centre of the disk one radius behind the sphere's centre: every point of it is on or
  // outside the sphere, so the photon's ray enters the scene instead of starting inside it.
  out.origin = sphere.center + (frame.s * disk.x + frame.t * disk.y - direction) * sphere.radius;
  if (pdf_direction > 0.0f) out.power = radiance * (kPi * sphere.radius * sphere.radius / pdf_direction);
  return out;
}

}  // namespace lanes
