// Per-target slab test of one ray against a wide node's child boxes (Kay and Kajiya 1986),
// a vector of children at a time, for the single-ray walk.

#if defined(LANES_SIMD_SLAB_TEST_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef LANES_SIMD_SLAB_TEST_INL_H_
#undef LANES_SIMD_SLAB_TEST_INL_H_
#else
#define LANES_SIMD_SLAB_TEST_INL_H_
#endif

#include <hwy/highway.h>

#include <cmath>
#include <limits>

#include "simd/traverse_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace traverse {

/// One ray as the single-ray node tests take it: reciprocals, the origin terms and tnear in
/// every lane, and the rows of WideNode::bounds that hold each axis's entry and exit planes
/// for it. kFused: slab distances as one multiply-add a plane (see OriginTerm), for rays
/// with FusedIsTight(); else the reference's (plane - origin) * (1 / d).
template <class D, bool kFused>
struct SlabRay {
  using V = hn::Vec<D>;
  V ix, iy, iz;
  V enter_x, enter_y, enter_z;  // kFused: -(o * (1 / d)) moved later; else the origin
  V exit_x, exit_y, exit_z;     // kFused: -(o * (1 / d)) moved earlier; unused otherwise
  V tnear;
  int near_x, near_y, near_z, far_x, far_y, far_z;

  SlabRay(D d, const PreparedRay& r)
      : ix(hn::Set(d, r.inv_dir[0])), iy(hn::Set(d, r.inv_dir[1])), iz(hn::Set(d, r.inv_dir[2])),
        enter_x(hn::Set(d, kFused ? -OriginTerm(r, 0, +1) : r.org[0])),
        enter_y(hn::Set(d, kFused ? -OriginTerm(r, 1, +1) : r.org[1])),
        enter_z(hn::Set(d, kFused ? -OriginTerm(r, 2, +1) : r.org[2])),
        exit_x(hn::Set(d, kFused ? -OriginTerm(r, 0, -1) : 0.0f)),
        exit_y(hn::Set(d, kFused ? -OriginTerm(r, 1, -1) : 0.0f)),
        exit_z(hn::Set(d, kFused ? -OriginTerm(r, 2, -1) : 0.0f)),
        tnear(hn::Set(d, r.tnear)),
        near_x(r.near_is_hi[0] ? 3 : 0), near_y(r.near_is_hi[1] ? 4 : 1), near_z(r.near_is_hi[2] ? 5 : 2),
        far_x(3 - near_x), far_y(5 - near_y), far_z(7 - near_z) {}

  // plane * (1 / d) - o * (1 / d) with o * (1 / d) moved away from the slab by 4 ulps (+ the
  // smallest normal, for denormal products): its rounding, and that of plane * (1 / d) where
  // the multiply-add is two operations (SSE4), then leave entry distances no later and exit
  // distances no earlier than (plane - o) * (1 / d) exactly, and the rounding left is
  // relative, as in the reference's form, which Widen() covers. One dependent operation
  // fewer per plane, on the walk's critical path.
  static float OriginTerm(const PreparedRay& r, int axis, int side) {
    const float p = r.org[axis] * r.inv_dir[axis];
    return p + float(side) * (std::fabs(p) * 0x1.0p-22f + std::numeric_limits<float>::min());
  }

  /// Whether the fused form culls as the reference's does. Not for a zero direction
  /// component: 1 / d is infinite, plane * inf - o * inf is inf - inf, NaN, and that axis
  /// then constrains nothing (conservative, but an axis-parallel ray would visit every node
  /// the other axes allow), where (plane - o) * inf tells which side of the plane the origin
  /// is. Nor where o * (1 / d) overflows, for the same reason.
  static bool FusedIsTight(const PreparedRay& r) {
    for (int a = 0; a < 3; ++a)
      if (!(std::fabs(r.inv_dir[a]) < kInf) || !(std::fabs(r.org[a] * r.inv_dir[a]) < 0x1.0p126f)) return false;
    return true;
  }

  /// `t1` widened to a conservative exit distance: Widen() for the fused form; for the
  /// reference's form with the reference's own two roundings (WidenDistance() in
  /// bvh_traversal.h), so that it decides every box as the scalar reference does.
  HWY_INLINE V WidenExit(D d, V t1) const {
    if constexpr (kFused) {
      return Widen(d, t1);
    } else {
      return hn::Add(t1, hn::Mul(hn::Abs(t1), hn::Set(d, kWidenRelative)));
    }
  }

  /// Entry (t0) and exit (t1, capped at tmax, not yet widened) distances of the ray into the
  /// boxes of children [i, i + Lanes(d)) of `node`.
  template <int N>
  HWY_INLINE void Interval(D d, const WideNode<N>& node, size_t i, V tmax, V* t0, V* t1) const {
    V t0x, t0y, t0z, t1x, t1y, t1z;
    if constexpr (kFused) {
      t0x = hn::MulAdd(hn::Load(d, node.bounds[near_x] + i), ix, enter_x);
      t0y = hn::MulAdd(hn::Load(d, node.bounds[near_y] + i), iy, enter_y);
      t0z = hn::MulAdd(hn::Load(d, node.bounds[near_z] + i), iz, enter_z);
      t1x = hn::MulAdd(hn::Load(d, node.bounds[far_x] + i), ix, exit_x);
      t1y = hn::MulAdd(hn::Load(d, node.bounds[far_y] + i), iy, exit_y);
      t1z = hn::MulAdd(hn::Load(d, node.bounds[far_z] + i), iz, exit_z);
    } else {
      t0x = (hn::Load(d, node.bounds[near_x] + i) - enter_x) * ix;
      t0y = (hn::Load(d, node.bounds[near_y] + i) - enter_y) * iy;
      t0z = (hn::Load(d, node.bounds[near_z] + i) - enter_z) * iz;
      t1x = (hn::Load(d, node.bounds[far_x] + i) - enter_x) * ix;
      t1y = (hn::Load(d, node.bounds[far_y] + i) - enter_y) * iy;
      t1z = (hn::Load(d, node.bounds[far_z] + i) - enter_z) * iz;
    }
    // Max/Min(slab, acc) return acc when the slab is NaN (0 * inf: origin on the plane,
    // direction parallel to it) on every target, so such a slab constrains nothing.
    *t0 = hn::Max(t0z, hn::Max(t0y, hn::Max(t0x, tnear)));
    *t1 = hn::Min(t1z, hn::Min(t1y, hn::Min(t1x, tmax)));
  }
};

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_SLAB_TEST_INL_H_
