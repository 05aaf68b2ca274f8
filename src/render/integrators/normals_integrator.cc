// `normals`: the absolute shading normal as a colour, black on a miss.
#include "render/integrators/integrator.h"
#include "render/assembly/scene.h"

namespace lanes {
namespace {

/// Its one buffer: the camera rays' hits.
struct NormalsBuffers {
  HitBatch hits;
};

class NormalsIntegrator final : public IntegratorWith<NormalsBuffers> {
 public:
  const char* name() const override { return "normals"; }

 protected:
  uint64_t Radiance(const Scene& scene, const RayBatch& rays, const TraceOptions& camera_trace, std::span<SampleStream>,
                    NormalsBuffers& buffers, std::span<Vec3> radiance) const override {
    scene.accel->Intersect(rays, &buffers.hits, camera_trace);
    const HitBatch& h = buffers.hits;
    for (size_t i = 0; i < rays.size(); ++i)
      radiance[i] = h.prim[i] == kInvalidPrim ? Vec3(0.0f) : Abs(scene.ShadingNormal(h.prim[i], h.u[i], h.v[i]));
    return rays.size();
  }
};

}  // namespace

std::unique_ptr<Integrator> MakeNormalsIntegrator() { return std::make_unique<NormalsIntegrator>(); }

}  // namespace lanes
