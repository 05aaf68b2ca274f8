#pragma once
// Target-independent per-ray set-up the traversal kernels share: the slab-test reciprocals
// and the shear of the watertight triangle test, computed exactly as the scalar reference
// (src/accel/bvh_traversal.cc) computes them, so every target sees the same numbers.
// Internal to simd/.

#include <cmath>
#include <cstdint>
#include <utility>

#include "simd/prepared_ray.h"
#include "simd/traverse.h"

namespace lanes::simd_detail {

using lanes::PreparedRay;

/// Which of the six shear permutations (kz and whether kx, ky are swapped) a ray uses; a
/// packet tests a triangle once per permutation its rays use.
inline int ShearClass(const PreparedRay& r) { return r.kz * 2 + (r.kx == (r.kz + 1) % 3 ? 0 : 1); }

/// Fills `out` for ray i (see lanes::PrepareRay for which rays must miss).
inline bool PrepareRay(const RaySpans& rays, size_t i, PreparedRay* out) {
  const float o[3] = {rays.ox[i], rays.oy[i], rays.oz[i]};
  const float d[3] = {rays.dx[i], rays.dy[i], rays.dz[i]};
  return lanes::PrepareRay(o, d, rays.tnear[i], rays.tfar[i], out);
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
