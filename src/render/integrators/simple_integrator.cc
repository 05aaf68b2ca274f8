// `simple`: one point light of power Φ, L = Φ/(4π²) · max(0, cos θ)/‖x − p‖² · V.
#include <algorithm>
#include <cmath>

#include "render/integrators/integrator.h"
#include "render/assembly/scene.h"
#include "render/integrators/shadow_batch.h"

namespace lanes {
namespace {

class SimpleIntegrator final : public Integrator {
 public:
  SimpleIntegrator(Vec3 position, Vec3 energy) : position_(position), energy_(energy) {}
  const char* name() const override { return "simple"; }

  uint64_t Li(const Scene& scene, const RayBatch& rays, std::span<Pcg32>, TraceScratch& s,
              std::span<Vec3> radiance) const override {
    scene.accel->Intersect(rays, &s.hits);
    BeginShadowBatch(s, rays.size());
    s.pending.resize(rays.size());
    size_t count = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
      radiance[i] = Vec3(0.0f);
      if (s.hits.prim[i] == kInvalidPrim) continue;
      const SurfacePoint sp = scene.Surface(s.hits.prim[i], s.hits.u[i], s.hits.v[i]);
      Vec3 to_light = position_ - sp.p;
      const float dist2 = Dot(to_light, to_light);
      const float dist = std::sqrt(dist2);
      to_light = to_light / dist;
      const float cos_theta = std::max(0.0f, Dot(sp.ns, to_light));
      if (!(cos_theta > 0) || !(dist2 > 0)) continue;
      s.pending[i] = energy_ * (cos_theta / (4.0f * kPi * kPi * dist2));
      const Vec3 origin = OffsetRayOrigin(sp, to_light, scene.scale());
      const float length = Length(position_ - origin);
      s.shadow_rays.Set(count, Ray{origin, to_light, 0.0f, length * (1.0f - 1e-4f)});
      s.shadow_owner[count++] = uint32_t(i);
    }
    TraceShadowBatch(scene, s, count);
    for (size_t k = 0; k < count; ++k)
      if (!s.occluded[k]) radiance[s.shadow_owner[k]] = s.pending[s.shadow_owner[k]];
    return rays.size() + count;
  }

 private:
  Vec3 position_, energy_;
};

}  // namespace

std::unique_ptr<Integrator> MakeSimpleIntegrator(Vec3 position, Vec3 energy) {
  return std::make_unique<SimpleIntegrator>(position, energy);
}

}  // namespace lanes
