#pragma once
// Secondary rays leaving a surface point: every integrator spawns its bounce, shadow and
// visibility rays here, so the origin offset (OffsetRayOrigin: 1e-5·max|p| + 1e-6·scene
// diagonal along the geometric normal) and the shadow ray's stop short of its light are
// written once.

#include <limits>

#include "core/ray_batch.h"
#include "core/vec.h"
#include "render/assembly/scene.h"

namespace lanes {

/// The fraction of the distance to a light point that a shadow ray stops short by, so it
/// cannot report the light's own surface (or, for a point light, nothing) as the occluder.
inline constexpr float kShadowRayShortfall = 1e-4f;

/// A ray leaving surface point s along unit direction dir, up to tfar, from an origin moved
/// off the surface to the side dir leaves on.
inline Ray SpawnRay(const SurfacePoint& s, Vec3 dir, float scene_scale,
                    float tfar = std::numeric_limits<float>::infinity()) {
  return Ray{OffsetRayOrigin(s, dir, scene_scale), dir, 0.0f, tfar};
}

/// Where a shadow ray that has `length` to go to its light point stops.
inline float ShadowRayEnd(float length) { return length * (1.0f - kShadowRayShortfall); }

/// A shadow ray from s to the point `target`, which lies along unit direction dir from s.p:
/// aimed from the offset origin at the target itself and stopping just short of it (along
/// dir from the moved origin the ray would meet the light early).
inline Ray SpawnRayTo(const SurfacePoint& s, Vec3 dir, Vec3 target, float scene_scale) {
  Ray ray = SpawnRay(s, dir, scene_scale);
  const Vec3 to_target = target - ray.origin;
  const float length = Length(to_target);
  ray.direction = to_target / length;
  ray.tfar = ShadowRayEnd(length);
  return ray;
}

}  // namespace lanes
