// `ao` and `av`: one hemisphere direction per camera hit and a visibility test along it.
//  ao: cosine-weighted about the shading normal, unbounded: the estimator of (1/π)∫V cos θ dω.
//  av: uniform about the shading normal, up to `length`; a camera ray that misses gives 1.
#include <limits>

#include "core/frame.h"
#include "core/warp.h"
#include "render/assembly/scene.h"
#include "render/integrators/integrator.h"
#include "render/integrators/spawn_ray.h"
#include "render/integrators/work_queues.h"

namespace lanes {
namespace {

/// A thread's buffers: the camera rays' hits and one visibility ray per hit.
struct VisibilityBuffers {
  HitBatch hits;
  ShadowQueue shadow;
};

class VisibilityIntegrator final : public IntegratorWith<VisibilityBuffers> {
 public:
  VisibilityIntegrator(bool cosine_weighted, float length, float miss_value, const char* name)
      : cosine_weighted_(cosine_weighted), length_(length), miss_value_(miss_value), name_(name) {}
  const char* name() const override { return name_; }

 protected:
  uint64_t Radiance(const Scene& scene, const RayBatch& rays, const TraceOptions& camera_trace, std::span<SampleStream> samples,
                    VisibilityBuffers& s, std::span<Vec3> radiance) const override {
    scene.accel->Intersect(rays, &s.hits, camera_trace);
    s.shadow.Reset(rays.size());
    for (size_t i = 0; i < rays.size(); ++i) {
      if (s.hits.prim[i] == kInvalidPrim) {
        radiance[i] = Vec3(miss_value_);
        continue;
      }
      const SurfacePoint sp = scene.Surface(s.hits.prim[i], s.hits.u[i], s.hits.v[i]);
      const Vec2 u = samples[i].Next2D();
      const Vec3 local = cosine_weighted_ ? SquareToCosineHemisphere(u) : SquareToUniformHemisphere(u);
      const Vec3 dir = Frame(sp.ns).ToWorld(local);
      s.shadow.Push(SpawnRay(sp, dir, scene.scale(), length_), uint32_t(i), Vec3(1.0f));
    }
    TraceShadowRays(scene, &s.shadow);
    for (size_t k = 0; k < s.shadow.size(); ++k)
      radiance[s.shadow.owner[k]] = s.shadow.occluded[k] ? Vec3(0.0f) : s.shadow.value[k];
    return rays.size() + s.shadow.size();
  }

 private:
  bool cosine_weighted_;
  float length_;
  float miss_value_;
  const char* name_;
};

}  // namespace

std::unique_ptr<Integrator> MakeAoIntegrator() {
  return std::make_unique<VisibilityIntegrator>(true, std::numeric_limits<float>::infinity(), 0.0f, "ao");
}

std::unique_ptr<Integrator> MakeAvIntegrator(float length) {
  return std::make_unique<VisibilityIntegrator>(false, length, 1.0f, "av");
}

}  // namespace lanes
