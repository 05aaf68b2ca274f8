#pragma once
// The ray/analytic-shape test every traversal kernel uses, one shape and one ray at a time in
// double precision (as Mitsuba 3 intersects its analytic shapes on the CPU). Plain C++, so
// the kernels of every Highway target and the scalar code share one definition and return
// the same hits bit for bit. Shapes are few next to triangles, and a leaf rarely holds more
// than one, so exactness is worth more here than lanes.
//
// The ray enters through the kernels' own set-up: its direction is taken as 1 / inv_dir,
// which every kernel holds bit-identically (within an ulp of the direction given; a zero
// component's infinite reciprocal gives 0 back), so no kernel has to carry the direction too.

#include <cmath>
#include <cstdint>
#include <utility>

#include "simd/wide_bvh_layout.h"

namespace lanes::simd_detail {

/// What IntersectShape found: t and the hit parameters the kernels store as (u, v): the
/// sphere's and cylinder's uv (u = phi / 2 pi, v = theta / pi or the height along the axis),
/// and the disk's object-space (x, y) (Mitsuba 3's own choice for its disk: the point, exactly).
struct ShapeHitParams {
  float t, u, v;
};

namespace shape_detail {

inline constexpr double kTwoPi = 6.283185307179586476925286766559;
inline constexpr double kPi = 3.141592653589793238462643383279;

/// phi in [0, 2 pi) of (x, y), over 2 pi.
inline double TurnOf(double x, double y) {
  double phi = std::atan2(y, x);
  if (phi < 0) phi += kTwoPi;
  return phi / kTwoPi;
}

/// The roots t0 <= t1 of a t^2 + 2 b t + c = 0, with the discriminant b^2 - a c given as
/// a (r^2 - |l|^2), l the point of the line nearest the axis or centre: the form of Haines,
/// Günther and Akenine-Möller 2019, "Precision Improvements for Ray/Sphere Intersection"
/// (Ray Tracing Gems, ch. 7), which keeps grazing rays and distant shapes exact where b^2 - a c
/// would cancel. Returns false when the line misses.
inline bool StableRoots(double a, double b, double c, double disc, double* t0, double* t1) {
  if (!(disc >= 0.0) || !(a > 0.0)) return false;
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  if (q == 0.0) {  // b = 0 and a tangent line: one double root at -b / a = 0
    *t0 = *t1 = 0.0;
    return true;
  }
  double r0 = c / q, r1 = q / a;
  if (r0 > r1) std::swap(r0, r1);
  *t0 = r0;
  *t1 = r1;
  return true;
}

/// Whether root t (double) lies in [tnear, tmax] as the float the kernels report.
inline bool InRange(double t, float tnear, float tmax) {
  const float f = float(t);
  return std::isfinite(f) && f >= tnear && f <= tmax;
}

}  // namespace shape_detail

/// The nearest hit of the ray (o, d) with shape `s` whose float t lies in [tnear, tmax];
/// false if there is none. A ray from inside a sphere or tube hits its far side.
inline bool IntersectShape(const ShapeRecord& s, const double o_world[3], const double d_world[3],
                           float tnear, float tmax, ShapeHitParams* out) {
  using namespace shape_detail;
  const double* m = s.world_to_object;
  double o[3], d[3];
  for (int r = 0; r < 3; ++r) {
    o[r] = m[4 * r] * o_world[0] + m[4 * r + 1] * o_world[1] + m[4 * r + 2] * o_world[2] + m[4 * r + 3];
    d[r] = m[4 * r] * d_world[0] + m[4 * r + 1] * d_world[1] + m[4 * r + 2] * d_world[2];
  }
  if (s.kind == kShapeDisk) {
    if (d[2] == 0.0) return false;
    const double t = -o[2] / d[2];
    const double x = o[0] + t * d[0], y = o[1] + t * d[1];
    if (!(x * x + y * y <= 1.0) || !InRange(t, tnear, tmax)) return false;
    *out = {float(t), float(x), float(y)};
    return true;
  }
  // Sphere: |o + t d|^2 = 1; cylinder: the same in x and y alone.
  const int dims = s.kind == kShapeSphere ? 3 : 2;
  double a = 0, b = 0, c = -1.0;
  for (int k = 0; k < dims; ++k) {
    a += d[k] * d[k];
    b += o[k] * d[k];
    c += o[k] * o[k];
  }
  if (!(a > 0.0)) return false;
  double l2 = 0;
  for (int k = 0; k < dims; ++k) {
    const double l = o[k] - (b / a) * d[k];
    l2 += l * l;
  }
  double t0, t1;
  if (!StableRoots(a, b, c, a * (1.0 - l2), &t0, &t1)) return false;
  for (const double t : {t0, t1}) {
    const double x = o[0] + t * d[0], y = o[1] + t * d[1], z = o[2] + t * d[2];
    if (s.kind == kShapeCylinder && !(z >= 0.0 && z <= 1.0)) continue;
    if (!InRange(t, tnear, tmax)) {
      // Past tmax the far root is farther still; short of tnear it may be the one.
      if (float(t) > tmax) return false;
      continue;
    }
    if (s.kind == kShapeSphere) {
      *out = {float(t), float(TurnOf(x, y)), float(std::atan2(std::hypot(x, y), z) / kPi)};
    } else {
      *out = {float(t), float(TurnOf(x, y)), float(z)};
    }
    return true;
  }
  return false;
}

}  // namespace lanes::simd_detail
