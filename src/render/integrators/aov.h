#pragma once
// Render passes for denoisers (--aov albedo,normal,depth): what the camera ray first hits,
// filtered through the same reconstruction filter as the image so they line up with it.
//  albedo: the BSDF's albedo colour (Bsdf::Albedo), 0 where the ray escapes;
//  normal: the world-space unit shading normal, 0 where the ray escapes;
//  depth:  the distance along the camera ray, 0 where the ray escapes.

#include <span>
#include <string>

#include "accel/trace_options.h"
#include "core/ray_batch.h"
#include "core/vec.h"

namespace lanes {

struct Scene;

struct AovRequest {
  bool albedo = false, normal = false, depth = false;
  bool any() const { return albedo || normal || depth; }
};

/// The layer names passes are written under in the EXR: lanes' own for --aov, or a scene's
/// (Mitsuba's aov integrator names its passes, and writes depth as channel T).
struct AovNames {
  std::string albedo = "albedo", normal = "normal", depth = "depth";
  std::string depth_channel = "Z";
};

/// Parses a comma list of albedo, normal, depth. False (and *error says why) otherwise.
bool ParseAovList(const std::string& text, AovRequest* out, std::string* error);

/// The passes of each camera ray; `hits` is scratch space for a closest-hit trace of them.
void ComputeAovs(const Scene& scene, const RayBatch& camera_rays, const TraceOptions& camera_trace, HitBatch* hits,
                 std::span<Vec3> albedo, std::span<Vec3> normal, std::span<Vec3> depth);

}  // namespace lanes
