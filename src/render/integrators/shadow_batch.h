#pragma once
// Collecting and tracing the shadow rays of a batch together.

#include "render/integrators/integrator.h"
#include "render/assembly/scene.h"

namespace lanes {

/// Starts an empty shadow batch sized for up to `capacity` rays.
inline void BeginShadowBatch(TraceScratch& s, size_t capacity) {
  s.shadow_rays.Resize(capacity);
  s.shadow_owner.resize(capacity);
}

/// Traces shadow rays [0, count) with the any-hit query; results land in s.occluded.
inline void TraceShadowBatch(const Scene& scene, TraceScratch& s, size_t count) {
  s.shadow_rays.Resize(count);
  s.shadow_owner.resize(count);
  scene.accel->Occluded(s.shadow_rays, &s.occluded);
}

}  // namespace lanes
