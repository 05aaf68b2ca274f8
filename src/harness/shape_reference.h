#pragma once
// The brute-force reference's analytic shapes: each ray against one sphere, disk or cylinder
// in long double, in world space, written apart from the kernels' test (simd/shape_test.h):
// no world-to-object map, no stable-root form, but the shape's own centre, axes and radius
// read off its object-to-world matrix and the textbook quadratics, in higher precision.
//
// The kernels see the ray's direction as 1 / (1 / d) rounded through float (within an ulp per
// component), compute in double and round t and the hit parameters to float; so each answer
// carries a bound on how far that can move it, and where it may turn a hit into a miss (a
// silhouette, the disk's rim, the tube's ends, tnear and tfar) either answer is right.

#include <vector>

#include "geometry/analytic_shape.h"

namespace lanes {

/// One root of the ray with a shape that a kernel may report.
struct ShapeRootAnswer {
  bool certain = false;  ///< hit whichever way the kernels' rounding goes
  /// t and the hit parameters as the kernels store them (AnalyticShape::SurfaceAt's), and
  /// bounds on the kernels' error on each; u is periodic (a turn) except on the disk.
  double t = 0, u = 0, v = 0, t_error = 0, u_error = 0, v_error = 0;
  bool periodic_u = false;
};

/// The roots in [tnear, tfar] of the ray (o, d) with `shape` that a float kernel may report
/// as its nearest hit, nearest first: the certain nearest hit, or every root near enough to
/// a boundary (of the surface, or of the interval) that rounding decides it. Empty when the
/// ray certainly misses.
std::vector<ShapeRootAnswer> ReferenceShapeRoots(const AnalyticShape& shape, const double o[3],
                                                 const double d[3], double tnear, double tfar);

}  // namespace lanes
