// `simple`: one point light of power Φ, L = Φ/(4π²) · max(0, cos θ)/‖x − p‖² · V.
#include <algorithm>
#include <cmath>

#include "render/assembly/scene.h"
#include "render/integrators/integrator.h"
#include "render/integrators/spawn_ray.h"
#include "render/integrators/work_queues.h"

namespace lanes {
namespace {

/// A thread's buffers: the camera rays' hits and their shadow rays toward the light.
struct SimpleBuffers {
  HitBatch hits;
  ShadowQueue shadow;
};

class SimpleIntegrator final : public IntegratorWith<SimpleBuffers> {
 public:
  SimpleIntegrator(Vec3 position, Vec3 energy) : position_(position), energy_(energy) {}
  const char* name() const override { return "simple"; }

 protected:
  uint64_t Radiance(const Scene& scene, const RayBatch& rays, const TraceOptions& camera_trace, std::span<SampleStream>,
                    SimpleBuffers& s, std::span<Vec3> radiance) const override {
    scene.accel->Intersect(rays, &s.hits, camera_trace);
    s.shadow.Reset(rays.size());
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
      // Along to_light from the offset origin, up to just short of the light's distance from it.
      Ray ray = SpawnRay(sp, to_light, scene.scale());
      ray.tfar = ShadowRayEnd(Length(position_ - ray.origin));
      s.shadow.Push(ray, uint32_t(i), energy_ * (cos_theta / (4.0f * kPi * kPi * dist2)));
    }
    TraceShadowRays(scene, &s.shadow);
    for (size_t k = 0; k < s.shadow.size(); ++k)
      if (!s.shadow.occluded[k]) radiance[s.shadow.owner[k]] = s.shadow.value[k];
    return rays.size() + s.shadow.size();
  }

 private:
  Vec3 position_, energy_;
};

}  // namespace

std::unique_ptr<Integrator> MakeSimpleIntegrator(Vec3 position, Vec3 energy) {
  return std::make_unique<SimpleIntegrator>(position, energy);
}

}  // namespace lanes
