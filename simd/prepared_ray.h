#pragma once
// Per-ray set-up shared by the scalar reference traversal (src/accel) and every SIMD kernel
// (simd/): the slab-test reciprocals and the shear of the watertight triangle test. One
// definition, so all of them see bit-identical numbers. Plain C++.

#include <cmath>
#include <limits>
#include <utility>

namespace lanes {

/// Direction components smaller than this fraction of the largest count as zero (2^-60).
inline constexpr float kNegligibleSlope = 0x1.0p-60f;

/// One ray, ready for the box and triangle tests.
struct PreparedRay {
  float org[3];
  float inv_dir[3];   ///< 1 / d, +-inf for a +-0 component (its sign the direction's sign bit)
  int near_is_hi[3];  ///< 1 where the direction's sign bit is set: that slab is entered at hi
  // Woop, Benthin, Wald 2013: kz is the dominant axis, kx, ky the others (swapped for a
  // negative d[kz] to keep the winding), s = (d[kx] / d[kz], d[ky] / d[kz], 1 / d[kz]).
  int kx, ky, kz;
  float sx, sy, sz;
  float tnear, tfar;
};

/// Fills `out`. Returns false for rays that must miss everything: tfar < tnear or either NaN,
/// a non-finite origin or direction component, or a zero direction (after denormal and
/// negligible components are flushed to zero).
inline bool PrepareRay(const float o[3], const float d_in[3], float tnear, float tfar, PreparedRay* out) {
  // Denormal direction components count as zero (sign kept). Their reciprocals overflow to
  // infinity, which the slab test reads as "parallel to the slab" while the shear still saw a
  // slope: a ray starting just outside a box could then miss the box of a triangle the
  // triangle test hits (found by the ray-file fuzzer). Every kernel flushes the same way.
  float d[3];
  for (int a = 0; a < 3; ++a)
    d[a] = std::fabs(d_in[a]) < std::numeric_limits<float>::min() ? std::copysign(0.0f, d_in[a]) : d_in[a];
  // So do components below kNegligibleSlope of the largest: the shear's products s * z then
  // underflow to 0 while the slab test still resolves the ray's sub-denormal offset in t,
  // and the two tests disagree on a ray touching an edge (found by the ray-file fuzzer).
  // Bending a ray by under 1e-18 radians is far below float resolution.
  const float largest = std::fmax(std::fabs(d[0]), std::fmax(std::fabs(d[1]), std::fabs(d[2])));
  for (int a = 0; a < 3; ++a)
    if (std::fabs(d[a]) < largest * kNegligibleSlope) d[a] = std::copysign(0.0f, d[a]);
  if (!(tfar >= tnear)) return false;
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(o[a]) || !std::isfinite(d[a])) return false;
  if (d[0] == 0.0f && d[1] == 0.0f && d[2] == 0.0f) return false;
  for (int a = 0; a < 3; ++a) {
    out->org[a] = o[a];
    out->inv_dir[a] = 1.0f / d[a];
    out->near_is_hi[a] = std::signbit(d[a]) ? 1 : 0;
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

}  // namespace lanes
