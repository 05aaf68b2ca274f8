#pragma once
// Integrators compute radiance for a batch of camera rays at once (a small wavefront):
// they trace the whole batch, shade it in SoA, and send shadow rays as one batch.

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core/ray_batch.h"
#include "core/error.h"
#include "core/rng.h"
#include "core/vec.h"
#include "render/integrators/path_state.h"

namespace lanes {

struct Scene;
class PropertyList;

/// Reusable per-thread buffers, so batches do not allocate.
struct TraceScratch {
  HitBatch hits;
  RayBatch shadow_rays;
  std::vector<uint8_t> occluded;
  std::vector<uint32_t> shadow_owner;  ///< which camera ray each shadow ray belongs to
  std::vector<Vec3> pending;           ///< per camera ray: radiance if its shadow ray is clear
  std::vector<Vec3> shadow_value;      ///< per shadow ray: what it adds if clear (path tracers)
  PathState paths, next_paths;         ///< the wavefront of the path tracers
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Nori's type name.
  virtual const char* name() const = 0;
  /// Work that needs the built scene (the photon map); Scene::BuildAccel calls it last.
  virtual void Preprocess(const Scene& scene) { (void)scene; }
  /// radiance[i] = Li for camera ray i; rngs[i] is that sample's own generator.
  /// Returns the number of rays traced (camera rays included).
  virtual uint64_t Li(const Scene& scene, const RayBatch& rays, std::span<Pcg32> rngs,
                      TraceScratch& scratch, std::span<Vec3> radiance) const = 0;
};

/// The integrator of Nori type `type`, configured from props; throws Error for an unknown
/// or unsupported type (where names the element).
std::unique_ptr<Integrator> MakeIntegrator(const std::string& type, const PropertyList& props,
                                           const SourceLocation& where);

std::unique_ptr<Integrator> MakeNormalsIntegrator();
std::unique_ptr<Integrator> MakeSimpleIntegrator(Vec3 position, Vec3 energy);
std::unique_ptr<Integrator> MakeAoIntegrator();
std::unique_ptr<Integrator> MakeAvIntegrator(float length);
/// Nori's photon mapper (`photonCount`, `photonRadius`; 0 = automatic); photons are traced
/// when the scene's accel is ready, on the first call (see photon_mapper.cc).
std::unique_ptr<Integrator> MakePhotonMapper(const PropertyList& props);

}  // namespace lanes
