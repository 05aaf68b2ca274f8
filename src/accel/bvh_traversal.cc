#include "accel/bvh_traversal.h"

#include <utility>

namespace lanes {

bool PrepareRay(const Ray& ray, PreparedRay* out) {
  const float o[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
  const float d[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
  return PrepareRay(o, d, ray.tnear, ray.tfar, out);
}

namespace {

struct StackEntry {
  uint32_t node;
  float entry;  // where the ray enters the node's box; skip it once the closest hit is nearer
};

inline bool LeafTriangle(const LeafTriangles& tris, uint32_t j, const PreparedRay& r, float* t,
                         float* u, float* v) {
  const float p0[3] = {tris.v0x[j], tris.v0y[j], tris.v0z[j]};
  const float p1[3] = {tris.v1x[j], tris.v1y[j], tris.v1z[j]};
  const float p2[3] = {tris.v2x[j], tris.v2y[j], tris.v2z[j]};
  return IntersectTriangle(r, p0, p1, p2, t, u, v);
}

}  // namespace

namespace {

/// The one walk of the binary tree. Closest hit (kAny false) descends into the nearer child
/// first and skips pending nodes the best hit has ruled out; any hit ends at the first hit,
/// so order does not pay for itself there: always left first.
template <bool kAny>
bool Walk(std::span<const Bvh2Node> nodes, const LeafTriangles& tris, const Ray& ray, TriangleHit* hit) {
  PreparedRay r;
  if (nodes.empty() || !PrepareRay(ray, &r)) return false;
  float best_t = r.tfar;  // inclusive bound: the prim tie-break lets the first hit at tfar in
  float entry;
  if (!IntersectBox(r, nodes[0], best_t, &entry)) return false;

  // Descent pushes at most one sibling per level, and no leaf is deeper than kBvhMaxDepth,
  // so the stack cannot overflow.
  StackEntry stack[kBvhMaxDepth];
  int size = 0;
  uint32_t current = 0;
  while (true) {
    const Bvh2Node& node = nodes[current];
    if (!node.IsLeaf()) {
      const uint32_t left = current + 1, right = node.offset;
      float t_left, t_right;
      const bool hit_left = IntersectBox(r, nodes[left], best_t, &t_left);
      const bool hit_right = IntersectBox(r, nodes[right], best_t, &t_right);
      if (hit_left && hit_right) {
        const bool left_first = kAny || t_left <= t_right;
        stack[size++] = left_first ? StackEntry{right, t_right} : StackEntry{left, t_left};
        current = left_first ? left : right;
        continue;
      }
      if (hit_left || hit_right) {
        current = hit_left ? left : right;
        continue;
      }
    } else {
      for (uint32_t j = node.offset, end = node.offset + node.count; j < end; ++j) {
        float t, u, v;
        if (!LeafTriangle(tris, j, r, &t, &u, &v) || !(t >= r.tnear && t <= best_t)) continue;
        if constexpr (kAny) return true;
        const uint32_t prim = tris.prim[j];
        if (t < best_t || prim < hit->prim) {
          best_t = t;
          *hit = {t, u, v, prim};
        }
      }
    }
    // Pop the nearest pending node the closest hit has not already ruled out.
    do {
      if (size == 0) return !kAny && hit->Hit();
      --size;
    } while (!kAny && stack[size].entry > WidenDistance(best_t));
    current = stack[size].node;
  }
}

}  // namespace

TriangleHit IntersectClosest(std::span<const Bvh2Node> nodes, const LeafTriangles& tris,
                             const Ray& ray) {
  TriangleHit hit;
  Walk<false>(nodes, tris, ray, &hit);
  return hit;
}

bool IntersectAny(std::span<const Bvh2Node> nodes, const LeafTriangles& tris, const Ray& ray) {
  TriangleHit unused;
  return Walk<true>(nodes, tris, ray, &unused);
}

}  // namespace lanes
