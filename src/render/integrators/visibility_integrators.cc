// `ao` and `av`: one hemisphere direction per camera hit and a visibility test along it.
//  ao: cosine-weighted about the shading normal, unbounded: the estimator of (1/π)∫V cos θ dω.
//  av: uniform about the shading normal, up to `length`; a camera ray that misses gives 1.
#include <limits>

#include "core/frame.h"
#include "core/warp.h"
#include "render/integrators/integrator.h"
#include "render/assembly/scene.h"
#include "render/integrators/shadow_batch.h"

namespace lanes {
namespace {

class VisibilityIntegrator final : public Integrator {
 public:
  VisibilityIntegrator(bool cosine_weighted, float length, float miss_value, const char* name)
      : cosine_weighted_(cosine_weighted), length_(length), miss_value_(miss_value), name_(name) {}
  const char* name() const override { return name_; }

  uint64_t Li(const Scene& scene, const RayBatch& rays, std::span<Pcg32> rngs, TraceScratch& s,
              std::span<Vec3> radiance) const override {
    scene.accel->Intersect(rays, &s.hits);
    BeginShadowBatch(s, rays.size());
    size_t count = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
      if (s.hits.prim[i] == kInvalidPrim) {
        radiance[i] = Vec3(miss_value_);
        continue;
      }
      const SurfacePoint sp = scene.Surface(s.hits.prim[i], s.hits.u[i], s.hits.v[i]);
      const Vec2 u(rngs[i].NextFloat(), rngs[i].NextFloat());
      const Vec3 local = cosine_weighted_ ? SquareToCosineHemisphere(u) : SquareToUniformHemisphere(u);
      const Vec3 dir = Frame(sp.ns).ToWorld(local);
      s.shadow_rays.Set(count, Ray{OffsetRayOrigin(sp, dir, scene.scale()), dir, 0.0f, length_});
      s.shadow_owner[count++] = uint32_t(i);
    }
    TraceShadowBatch(scene, s, count);
    for (size_t k = 0; k < count; ++k) radiance[s.shadow_owner[k]] = Vec3(s.occluded[k] ? 0.0f : 1.0f);
    return rays.size() + count;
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
