#include "harness/brute_force.h"

namespace lanes {
namespace {

// Calls visit(global_prim, t, u, v) for every hit in [tnear, tfar]; stops when it returns true.
template <typename Visit>
void ForEachHit(std::span<const MeshSoA* const> meshes, const Ray& ray, Visit&& visit) {
  PreparedRay r;
  if (!PrepareRay(ray, &r)) return;
  uint32_t base = 0;
  for (const MeshSoA* mesh : meshes) {
    const uint32_t n = uint32_t(mesh->TriangleCount());
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t a = mesh->i0[i], b = mesh->i1[i], c = mesh->i2[i];
      const float p0[3] = {mesh->px[a], mesh->py[a], mesh->pz[a]};
      const float p1[3] = {mesh->px[b], mesh->py[b], mesh->pz[b]};
      const float p2[3] = {mesh->px[c], mesh->py[c], mesh->pz[c]};
      float t, u, v;
      if (IntersectTriangle(r, p0, p1, p2, &t, &u, &v) && t >= r.tnear && t <= r.tfar &&
          visit(base + i, t, u, v)) {
        return;
      }
    }
    base += n;
  }
}

}  // namespace

TriangleHit BruteForceClosest(std::span<const MeshSoA* const> meshes, const Ray& ray) {
  TriangleHit hit;
  ForEachHit(meshes, ray, [&](uint32_t prim, float t, float u, float v) {
    if (!hit.Hit() || t < hit.t || (t == hit.t && prim < hit.prim)) hit = {t, u, v, prim};
    return false;
  });
  return hit;
}

bool BruteForceAny(std::span<const MeshSoA* const> meshes, const Ray& ray) {
  bool any = false;
  ForEachHit(meshes, ray, [&](uint32_t, float, float, float) { return any = true; });
  return any;
}

void BruteForceIntersect(std::span<const MeshSoA* const> meshes, const RayBatch& rays,
                         HitBatch* hits) {
  hits->Resize(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) {
    const TriangleHit h = BruteForceClosest(meshes, rays.Get(i));
    hits->t[i] = h.t;
    hits->u[i] = h.u;
    hits->v[i] = h.v;
    hits->prim[i] = h.prim;
  }
}

void BruteForceOccluded(std::span<const MeshSoA* const> meshes, const RayBatch& rays,
                        std::vector<uint8_t>* occluded) {
  occluded->resize(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) {
    (*occluded)[i] = BruteForceAny(meshes, rays.Get(i)) ? 1 : 0;
  }
}

}  // namespace lanes
