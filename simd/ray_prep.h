#pragma once
// Target-independent per-ray set-up the traversal kernels share: the slab-test reciprocals
// and the shear of the watertight triangle test, computed exactly as the scalar reference
// (src/accel/bvh_traversal.cc) computes them, so every target sees the same numbers.
// Internal to simd/.

#include <cmath>
#include <cstdint>
#include <utility>

#include "simd/traverse.h"

namespace lanes::simd_detail {

/// One ray, ready for the box and triangle tests.
struct PreparedRay {
  float org[3];
  float inv_dir[3];  // 1 / d: +-inf for a +-0 component, its sign the direction's sign bit
  int neg[3];        // 1 where the direction's sign bit is set (that slab is entered at max)
  // Woop, Benthin, Wald 2013: kz is the dominant axis, kx, ky the others (swapped for a
  // negative d[kz] to keep the winding), s = (d[kx] / d[kz], d[ky] / d[kz], 1 / d[kz]).
  int kx, ky, kz;
  float sx, sy, sz;
  float tnear, tfar;
};

/// Which of the six shear permutations (kz and whether kx, ky are swapped) a ray uses; a
/// packet tests a triangle once per permutation its rays use.
inline int ShearClass(const PreparedRay& r) { return r.kz * 2 + (r.kx == (r.kz + 1) % 3 ? 0 : 1); }

/// Fills `out` for ray i. Returns false for rays that must miss: tfar < tnear or either NaN,
/// a non-finite origin or direction component, or a zero direction.
inline bool PrepareRay(const RaySpans& rays, size_t i, PreparedRay* out) {
  const float o[3] = {rays.ox[i], rays.oy[i], rays.oz[i]};
  const float d[3] = {rays.dx[i], rays.dy[i], rays.dz[i]};
  const float tnear = rays.tnear[i], tfar = rays.tfar[i];
  if (!(tfar >= tnear)) return false;
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(o[a]) || !std::isfinite(d[a])) return false;
  if (d[0] == 0.0f && d[1] == 0.0f && d[2] == 0.0f) return false;
  for (int a = 0; a < 3; ++a) {
    out->org[a] = o[a];
    out->inv_dir[a] = 1.0f / d[a];
    out->neg[a] = std::signbit(d[a]) ? 1 : 0;
  }
  const float ax = std::fabs(d[0]), ay = std::fabs(d[1]), az = std::fabs(d[2]);
  const int kz = (ax >= ay && ax >= az) ? 0 : (ay >= az ? 1 : 2);
  int kx = (kz + 1) % 3;
  int ky = (kx + 1) % 3;
  if (d[kz] < 0.0f) std::swap(kx, ky);
  out->kx = kx;
  out->ky = ky;
  out->kz = kz;
  out->sx = d[kx] / d[kz];
  out->sy = d[ky] / d[kz];
  out->sz = 1.0f / d[kz];
  out->tnear = tnear;
  out->tfar = tfar;
  return true;
}

/// The reference's second chance for edge functions that came out exactly 0 in float: redone
/// from the same sheared float corners in double, then rounded back, so the decision at a
/// shared edge or vertex is the same for both triangles sharing it and for every target.
inline void EdgeFunctionsInDouble(float sax, float say, float sbx, float sby, float scx, float scy,
                                  float* eu, float* ev, float* ew) {
  *eu = float(double(scx) * double(sby) - double(scy) * double(sbx));
  *ev = float(double(sax) * double(scy) - double(say) * double(scx));
  *ew = float(double(sbx) * double(say) - double(sby) * double(sax));
}

/// Upper bound on single-ray stack entries for an N-wide tree no deeper than `depth`: an
/// ordered descent pushes at most N - 1 siblings per level, plus one node's children in flight.
constexpr int StackCapacity(int n, int depth) { return depth * (n - 1) + n; }

}  // namespace lanes::simd_detail
