#include "render/integrators/aov.h"

#include "render/assembly/scene.h"

namespace lanes {

bool ParseAovList(const std::string& text, AovRequest* out, std::string* error) {
  AovRequest r;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find(',', start), text.size());
    const std::string name = text.substr(start, end - start);
    if (name == "albedo") r.albedo = true;
    else if (name == "normal") r.normal = true;
    else if (name == "depth") r.depth = true;
    else {
      *error = "unknown AOV '" + name + "' (expected a comma list of albedo, normal, depth)";
      return false;
    }
    start = end + 1;
  }
  *out = r;
  return true;
}

void ComputeAovs(const Scene& scene, const RayBatch& camera_rays, const TraceOptions& camera_trace, HitBatch* hits,
                 std::span<Vec3> albedo, std::span<Vec3> normal, std::span<Vec3> depth) {
  scene.accel->Intersect(camera_rays, hits, camera_trace);
  for (size_t i = 0; i < camera_rays.size(); ++i) {
    if (hits->prim[i] == kInvalidPrim) {
      albedo[i] = normal[i] = depth[i] = Vec3(0.0f);
      continue;
    }
    const SurfacePoint sp = scene.Surface(hits->prim[i], hits->u[i], hits->v[i]);
    albedo[i] = scene.bsdfs[sp.mesh].Albedo(sp.TextureAt());
    normal[i] = sp.ns;
    depth[i] = Vec3(hits->t[i], 0.0f, 0.0f);
  }
}

}  // namespace lanes
