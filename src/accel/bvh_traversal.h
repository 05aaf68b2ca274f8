#pragma once
// Scalar single-ray traversal of a Bvh2 and the watertight ray/triangle test it shares with
// the brute-force reference. A later SIMD layer replaces the loops, not these contracts.

#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include "accel/bvh2.h"
#include "accel/leaf_triangles.h"
#include "core/ray_batch.h"
#include "simd/prepared_ray.h"

namespace lanes {

/// A closest-hit result: t along the ray, barycentrics u, v of corners 1 and 2, and the
/// global primitive (kInvalidPrim with t = +inf on a miss).
struct TriangleHit {
  float t = std::numeric_limits<float>::infinity();
  float u = 0.0f;
  float v = 0.0f;
  uint32_t prim = kInvalidPrim;

  bool Hit() const { return prim != kInvalidPrim; }
};

/// Fills `out` from `ray`. Returns false for rays that must miss everything: a NaN or infinite
/// origin or direction component, a zero direction, a NaN tnear/tfar, or tfar < tnear.
bool PrepareRay(const Ray& ray, PreparedRay* out);

/// Watertight ray/triangle test (Woop, Benthin, Wald 2013, "Watertight Ray/Triangle
/// Intersection", JCGT 2(1)). Two-sided. The vertices are sheared into a ray-aligned frame
/// and the edge functions computed from them, so two triangles sharing an edge (bit-identical
/// vertices) evaluate it identically up to sign: a ray through a shared edge or vertex cannot
/// slip between them. Edge functions that come out exactly zero in float are redone in
/// double to decide the side more precisely. Returns true and fills t (unbounded; the caller
/// checks its interval), u, v on a hit; degenerate triangles (det == 0) and non-finite results
/// (overflow, NaN input) never hit.
inline bool IntersectTriangle(const PreparedRay& r, const float p0[3], const float p1[3],
                              const float p2[3], float* t, float* u, float* v) {
  const float ax = p0[r.kx] - r.org[r.kx], ay = p0[r.ky] - r.org[r.ky], az = p0[r.kz] - r.org[r.kz];
  const float bx = p1[r.kx] - r.org[r.kx], by = p1[r.ky] - r.org[r.ky], bz = p1[r.kz] - r.org[r.kz];
  const float cx = p2[r.kx] - r.org[r.kx], cy = p2[r.ky] - r.org[r.ky], cz = p2[r.kz] - r.org[r.kz];
  // Shear so the ray runs along +z through the origin.
  const float sax = ax - r.sx * az, say = ay - r.sy * az;
  const float sbx = bx - r.sx * bz, sby = by - r.sy * bz;
  const float scx = cx - r.sx * cz, scy = cy - r.sy * cz;
  // Edge functions; U weighs corner 0, V corner 1, W corner 2.
  float eu = scx * sby - scy * sbx;
  float ev = sax * scy - say * scx;
  float ew = sbx * say - sby * sax;
  if (eu == 0.0f || ev == 0.0f || ew == 0.0f) {
    eu = float(double(scx) * double(sby) - double(scy) * double(sbx));
    ev = float(double(sax) * double(scy) - double(say) * double(scx));
    ew = float(double(sbx) * double(say) - double(sby) * double(sax));
  }
  if ((eu < 0.0f || ev < 0.0f || ew < 0.0f) && (eu > 0.0f || ev > 0.0f || ew > 0.0f)) {
    return false;
  }
  const float det = eu + ev + ew;
  // Overflowed (inf/NaN) edge functions would turn into hits at t = 0 with junk barycentrics.
  if (det == 0.0f || !std::isfinite(det)) return false;
  const float tz = eu * (r.sz * az) + ev * (r.sz * bz) + ew * (r.sz * cz);
  const float inv_det = 1.0f / det;
  *t = tz * inv_det;
  *u = ev * inv_det;
  *v = ew * inv_det;
  return std::isfinite(*t);
}

/// Widens a distance by 2 gamma(3) of its magnitude (Ize 2013, "Robust BVH Ray Traversal",
/// JCGT 2(2)), whatever its sign, so that box distances rounded one way and triangle
/// distances rounded the other never cull a hit.
inline float WidenDistance(float t) {
  constexpr float kGamma3x2 = 2.0f * (3.0f * 0x1.0p-24f) / (1.0f - 3.0f * 0x1.0p-24f);
  return t + std::fabs(t) * kGamma3x2;
}

/// Slab test of the box [lo, hi] against [r.tnear, tmax]; on a hit, *entry is where the ray
/// enters it. Conservative: the exit distance (tmax included) is widened by WidenDistance(),
/// and a 0 * inf = NaN slab (origin on a slab plane, direction parallel to it) constrains
/// nothing, so a ray in the plane of a flat box still enters it.
inline bool IntersectBox(const PreparedRay& r, const float lo[3], const float hi[3], float tmax,
                         float* entry) {
  float t0 = r.tnear, t1 = tmax;
  for (int a = 0; a < 3; ++a) {
    const float tlo = (lo[a] - r.org[a]) * r.inv_dir[a];
    const float thi = (hi[a] - r.org[a]) * r.inv_dir[a];
    const float tn = r.near_is_hi[a] ? thi : tlo;
    const float tf = r.near_is_hi[a] ? tlo : thi;
    // Written as compare-and-select so a NaN operand leaves the interval unchanged.
    t0 = tn > t0 ? tn : t0;
    t1 = tf < t1 ? tf : t1;
  }
  *entry = t0;
  return t0 <= WidenDistance(t1);
}

/// IntersectBox() with a binary node's box.
inline bool IntersectBox(const PreparedRay& r, const Bvh2Node& node, float tmax, float* entry) {
  return IntersectBox(r, node.lo, node.hi, tmax, entry);
}

/// Closest hit of one ray in [tnear, tfar] over the tree. Of hits at exactly equal t the lower
/// global prim wins, so the result does not depend on traversal order.
TriangleHit IntersectClosest(std::span<const Bvh2Node> nodes, const LeafTriangles& tris,
                             const Ray& ray);
/// Whether anything is hit in [tnear, tfar]; stops at the first hit found.
bool IntersectAny(std::span<const Bvh2Node> nodes, const LeafTriangles& tris, const Ray& ray);

}  // namespace lanes
