#pragma once
// Integrators compute radiance for a batch of camera rays at once (a small wavefront):
// they trace the whole batch, shade it in SoA, and send shadow rays as one batch.

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "accel/trace_options.h"
#include "core/ray_batch.h"
#include "core/error.h"
#include "core/rank_group.h"
#include "render/samplers/sample_stream.h"
#include "core/vec.h"

namespace lanes {

struct Scene;
class PropertyList;

/// A thread's reusable buffers for one integrator, so its batches do not allocate. Each
/// integrator has its own kind (IntegratorWith), made by its NewScratch.
class IntegratorScratch {
 public:
  virtual ~IntegratorScratch() = default;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Nori's type name.
  virtual const char* name() const = 0;
  /// Work that needs the built scene (the photon map); Scene::BuildAccel calls it last. Work
  /// shared out across `ranks` must leave every rank with what one process would compute.
  virtual void Preprocess(const Scene& scene, const RankGroup& ranks) { (void)scene, (void)ranks; }
  /// Empty buffers of the kind Li needs; one per thread, kept from batch to batch.
  virtual std::unique_ptr<IntegratorScratch> NewScratch() const = 0;
  /// radiance[i] = Li for camera ray i; samples[i] is that pixel sample's stream of dimensions
  /// (its camera position already taken). scratch
  /// comes from this integrator's NewScratch. camera_trace is how the camera rays are traced
  /// (the renderer states their order there); later segments use the defaults. Returns the
  /// number of rays traced (camera rays included).
  virtual uint64_t Li(const Scene& scene, const RayBatch& rays, const TraceOptions& camera_trace,
                      std::span<SampleStream> samples, IntegratorScratch& scratch, std::span<Vec3> radiance) const = 0;
};

/// An integrator whose buffers are a Buffers (default-constructible): it implements
/// Radiance with them, and NewScratch and Li follow.
template <typename Buffers>
class IntegratorWith : public Integrator {
 public:
  std::unique_ptr<IntegratorScratch> NewScratch() const final { return std::make_unique<Holder>(); }
  uint64_t Li(const Scene& scene, const RayBatch& rays, const TraceOptions& camera_trace, std::span<SampleStream> samples,
              IntegratorScratch& scratch, std::span<Vec3> radiance) const final {
    Holder* holder = dynamic_cast<Holder*>(&scratch);
    LANES_CHECK(holder && "scratch from another kind of integrator");
    return Radiance(scene, rays, camera_trace, samples, holder->buffers, radiance);
  }

 protected:
  /// Li with this integrator's own buffers.
  virtual uint64_t Radiance(const Scene& scene, const RayBatch& rays, const TraceOptions& camera_trace,
                            std::span<SampleStream> samples, Buffers& buffers, std::span<Vec3> radiance) const = 0;

 private:
  struct Holder final : IntegratorScratch {
    Buffers buffers;
  };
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
