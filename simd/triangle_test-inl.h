// Per-target watertight ray/triangle test, one ray/triangle pair per lane, for every
// traversal kernel. The thin traverse_*.cc files that include the kernels start with
// `#pragma GCC optimize("fp-contract=off")`, for the reason below.
//
// Exactness. Every kernel must return the scalar reference's hits bit for bit (ties aside),
// so the triangle test repeats the reference's float operations in the same order, with no
// fused multiply-add: GCC would otherwise contract Highway's Mul + Sub into FMAs on the AVX2
// and AVX-512 targets (-ffp-contract=fast is its default even with -std=c++20), and FMA
// both changes t in the last bit and breaks the antisymmetry of the edge functions that
// watertightness rests on. Box tests only have to be conservative: they widen the exit
// distance by 2 gamma(3) (Ize 2013); the packet kernels keep the reference's
// (plane - origin) * (1 / d) form, the single-ray ones a multiply-add form (SlabRay).

#if defined(LANES_SIMD_TRIANGLE_TEST_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef LANES_SIMD_TRIANGLE_TEST_INL_H_
#undef LANES_SIMD_TRIANGLE_TEST_INL_H_
#else
#define LANES_SIMD_TRIANGLE_TEST_INL_H_
#endif

#include <hwy/highway.h>

#include "simd/traverse_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace traverse {

/// The reference's double-precision retry, for the lanes in `redo` (those with an edge
/// function exactly 0): rare, so it goes through memory lane by lane.
template <class D, class V = hn::Vec<D>>
HWY_NOINLINE void RedoEdgeFunctionsInDouble(D d, hn::Mask<D> redo, V sax, V say, V sbx, V sby,
                                            V scx, V scy, V* eu, V* ev, V* ew) {
  alignas(64) float a[6][kMaxFloatLanes];
  alignas(64) float e[3][kMaxFloatLanes];
  hn::Store(sax, d, a[0]);
  hn::Store(say, d, a[1]);
  hn::Store(sbx, d, a[2]);
  hn::Store(sby, d, a[3]);
  hn::Store(scx, d, a[4]);
  hn::Store(scy, d, a[5]);
  hn::Store(*eu, d, e[0]);
  hn::Store(*ev, d, e[1]);
  hn::Store(*ew, d, e[2]);
  for (uint32_t bits = MaskBits(d, redo); bits != 0; bits &= bits - 1) {
    const int i = __builtin_ctz(bits);
    simd_detail::EdgeFunctionsInDouble(a[0][i], a[1][i], a[2][i], a[3][i], a[4][i], a[5][i],
                                       &e[0][i], &e[1][i], &e[2][i]);
  }
  *eu = hn::Load(d, e[0]);
  *ev = hn::Load(d, e[1]);
  *ew = hn::Load(d, e[2]);
}

/// Three coordinates, a vector each: one point per lane.
template <class D>
struct LanePoint {
  hn::Vec<D> x, y, z;
};

/// One ray per lane as the triangle test takes it (PreparedRay's triangle part): the origin
/// in the ray's (kx, ky, kz) frame, the shear s = (d[kx] / d[kz], d[ky] / d[kz], 1 / d[kz]),
/// and tnear.
template <class D>
struct TriangleRay {
  LanePoint<D> org;
  LanePoint<D> shear;
  hn::Vec<D> tnear;
};

/// One triangle per lane: its corners' components in the ray's (kx, ky, kz) order.
template <class D>
struct TriangleCorners {
  LanePoint<D> p0, p1, p2;
};

/// What the triangle test found: the lanes that hit, and their t and barycentrics u, v
/// (corners 1 and 2), defined only in those lanes.
template <class D>
struct LaneHits {
  hn::Mask<D> hit;
  hn::Vec<D> t, u, v;
};

/// Woop, Benthin, Wald 2013, "Watertight Ray/Triangle Intersection" (JCGT 2(1)), two-sided,
/// one triangle/ray pair per lane, with the float operations of IntersectTriangle() in
/// bvh_traversal.h in the same order. Returns the lanes of `lanes` (those that hold a
/// triangle) that hit in [tnear, tmax] at a finite t; t, u, v are computed only when one
/// of them passes the edge test.
template <class D, class V = hn::Vec<D>>
HWY_INLINE LaneHits<D> Watertight(D d, hn::Mask<D> lanes, const TriangleRay<D>& ray,
                                  const TriangleCorners<D>& tri, V tmax) {
  const LanePoint<D>& o = ray.org;
  const V sx = ray.shear.x, sy = ray.shear.y, sz = ray.shear.z;
  const V ax = tri.p0.x - o.x, ay = tri.p0.y - o.y, az = tri.p0.z - o.z;
  const V bx = tri.p1.x - o.x, by = tri.p1.y - o.y, bz = tri.p1.z - o.z;
  const V cx = tri.p2.x - o.x, cy = tri.p2.y - o.y, cz = tri.p2.z - o.z;
  const V sax = ax - sx * az, say = ay - sy * az;
  const V sbx = bx - sx * bz, sby = by - sy * bz;
  const V scx = cx - sx * cz, scy = cy - sy * cz;
  V eu = scx * sby - scy * sbx;
  V ev = sax * scy - say * scx;
  V ew = sbx * say - sby * sax;
  const V zero = hn::Zero(d);
  const auto redo =
      hn::And(lanes, hn::Or(hn::Or(hn::Eq(eu, zero), hn::Eq(ev, zero)), hn::Eq(ew, zero)));
  if (HWY_UNLIKELY(!hn::AllFalse(d, redo))) {
    RedoEdgeFunctionsInDouble(d, redo, sax, say, sbx, sby, scx, scy, &eu, &ev, &ew);
  }
  const auto any_negative = hn::Or(hn::Or(hn::Lt(eu, zero), hn::Lt(ev, zero)), hn::Lt(ew, zero));
  const auto any_positive = hn::Or(hn::Or(hn::Gt(eu, zero), hn::Gt(ev, zero)), hn::Gt(ew, zero));
  const V det = eu + ev + ew;
  // As the reference: a zero det (degenerate) or a non-finite one (overflowed edge
  // functions) never hits, and neither does a non-finite t.
  const V inf = hn::Set(d, kInf);
  const V abs_det = hn::Abs(det);
  LaneHits<D> out;
  out.hit = hn::AndNot(hn::And(any_negative, any_positive),
                       hn::And(lanes, hn::And(hn::Gt(abs_det, zero), hn::Lt(abs_det, inf))));
  // Most triangles a ray meets are misses: skip the division for them.
  if (hn::AllFalse(d, out.hit)) return out;
  const V tz = eu * (sz * az) + ev * (sz * bz) + ew * (sz * cz);
  const V inv_det = hn::Set(d, 1.0f) / det;
  out.t = tz * inv_det;
  out.u = ev * inv_det;
  out.v = ew * inv_det;
  out.hit = hn::And(hn::And(out.hit, hn::Lt(hn::Abs(out.t), inf)),
                    hn::And(hn::Ge(out.t, ray.tnear), hn::Le(out.t, tmax)));
  return out;
}

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_TRIANGLE_TEST_INL_H_
