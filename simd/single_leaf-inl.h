// Per-target leaf test of one ray: a leaf's triangles in the lanes, for the single-ray walk
// and for the packet walk's rays that reach a leaf nearly alone.

#if defined(LANES_SIMD_SINGLE_LEAF_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef LANES_SIMD_SINGLE_LEAF_INL_H_
#undef LANES_SIMD_SINGLE_LEAF_INL_H_
#else
#define LANES_SIMD_SINGLE_LEAF_INL_H_
#endif

#include <hwy/highway.h>

#include "simd/hit_epilog-inl.h"
#include "simd/shape_test.h"
#include "simd/traverse_common-inl.h"
#include "simd/triangle_test-inl.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace traverse {

/// Vector of the leaf tests that take a leaf's triangles in the lanes: a whole leaf of up to
/// 16 triangles where the target has 16 lanes. Narrower leaves take the same vector, their
/// rows read on into the next ones (the block array ends in a spare block for the last
/// leaf's) and the lanes past the triangles masked: where the vector units are full width,
/// a 16-lane test costs what a 4- or 8-lane one does, and no branch on the leaf's width is
/// needed.
using LeafRowTag = hn::CappedTag<float, kMaxLeafTriangles>;

/// `r` in every lane, as the triangle test takes it.
template <class D>
HWY_INLINE TriangleRay<D> BroadcastTriangleRay(D d, const PreparedRay& r) {
  return {{hn::Set(d, r.org[r.kx]), hn::Set(d, r.org[r.ky]), hn::Set(d, r.org[r.kz])},
          {hn::Set(d, r.sx), hn::Set(d, r.sy), hn::Set(d, r.sz)},
          hn::Set(d, r.tnear)};
}

/// One ray against the triangles of triangle leaf `ref`, a LeafRowTag vector at a time, the
/// hits going through HitEpilog<kAny>::OneRay. Returns whether the ray's query is done (kAny:
/// a hit).
template <bool kAny>
HWY_INLINE bool SingleTriangles(const TriBlock* blocks, uint32_t ref, const PreparedRay& r,
                                SingleHit* hit) {
  using D = LeafRowTag;
  const D d;
  const TriangleRay<D> ray = BroadcastTriangleRay(d, r);
  const uint32_t count = LeafTriangleCount(ref), width = LeafLanes(ref);
  // Row a of corner c holds component a of the leaf's corners c: the ray's axes pick three.
  const float* base = LeafRow(blocks, ref, 0);
  const float* x = base + width * r.kx;
  const float* y = base + width * r.ky;
  const float* z = base + width * r.kz;
  const size_t corner = 3 * width;
  for (uint32_t j = 0; j < count; j += uint32_t(hn::Lanes(d))) {
    const TriangleCorners<D> tri = {
        {hn::LoadU(d, x + j), hn::LoadU(d, y + j), hn::LoadU(d, z + j)},
        {hn::LoadU(d, x + corner + j), hn::LoadU(d, y + corner + j), hn::LoadU(d, z + corner + j)},
        {hn::LoadU(d, x + 2 * corner + j), hn::LoadU(d, y + 2 * corner + j),
         hn::LoadU(d, z + 2 * corner + j)}};
    // Lanes past the leaf's triangles hold padding or, where a row is narrower than the
    // vector, the next rows: not triangles.
    const LaneHits<D> h =
        Watertight(d, hn::FirstN(d, count - j), ray, tri, hn::Set(d, hit->t));
    const auto prim_of = [&](uint32_t i) { return LeafPrim(blocks, ref, j + i); };
    if (HitEpilog<kAny>::OneRay(d, h, prim_of, hit)) return true;
  }
  return false;
}

/// The ray's origin and direction (1 / inv_dir, see shape_test.h) in double, as
/// IntersectShape takes them.
struct ShapeRay {
  double o[3], d[3];
};
HWY_INLINE ShapeRay ShapeRayOf(const float org[3], const float inv_dir[3]) {
  ShapeRay s;
  for (int a = 0; a < 3; ++a) {
    s.o[a] = org[a];
    s.d[a] = 1.0 / double(inv_dir[a]);
  }
  return s;
}

/// One ray against the triangles and shapes of leaf `ref` (HasShapes(ref)): the triangles
/// through SingleTriangles, then the shapes a LeafRowTag vector of them at a time, their hits
/// through the same epilog. Out of line: triangle leaves never come here.
template <bool kAny>
HWY_NOINLINE bool SingleShapeLeaf(const TriBlock* blocks, uint32_t ref, const PreparedRay& r,
                                  SingleHit* hit) {
  const ShapeLeafHeader header = LeafHeader(blocks, ref);
  if (header.triangles != 0 && SingleTriangles<kAny>(blocks, header.triangles, r, hit)) return true;
  using D = LeafRowTag;
  const D d;
  const uint32_t lanes = uint32_t(hn::Lanes(d));
  const ShapeRay ray = ShapeRayOf(r.org, r.inv_dir);
  alignas(64) float ts[kMaxFloatLanes], us[kMaxFloatLanes], vs[kMaxFloatLanes];
  uint32_t prims[kMaxFloatLanes];
  for (uint32_t j = 0; j < header.shape_count; j += lanes) {
    for (uint32_t i = 0; i < lanes; ++i) {
      ts[i] = kNaN;
      us[i] = vs[i] = 0.0f;
      prims[i] = kPaddingPrim;
      if (j + i >= header.shape_count) continue;
      const ShapeRecord shape = LeafShape(blocks, ref, header, j + i);
      prims[i] = shape.prim;
      simd_detail::ShapeHitParams h;
      if (simd_detail::IntersectShape(shape, ray.o, ray.d, r.tnear, hit->t, &h)) {
        ts[i] = h.t;
        us[i] = h.u;
        vs[i] = h.v;
      }
    }
    LaneHits<D> h;
    h.t = hn::Load(d, ts);
    h.u = hn::Load(d, us);
    h.v = hn::Load(d, vs);
    h.hit = hn::Not(hn::IsNaN(h.t));
    const auto prim_of = [&](uint32_t i) { return prims[i]; };
    if (HitEpilog<kAny>::OneRay(d, h, prim_of, hit)) return true;
  }
  return false;
}

/// One ray against leaf `ref`: its triangles (SingleTriangles), or its triangles and shapes.
/// Returns whether the ray's query is done (kAny: a hit).
template <bool kAny>
HWY_INLINE bool SingleLeaf(const TriBlock* blocks, uint32_t ref, const PreparedRay& r,
                           SingleHit* hit) {
  if (HWY_UNLIKELY(HasShapes(ref))) return SingleShapeLeaf<kAny>(blocks, ref, r, hit);
  return SingleTriangles<kAny>(blocks, ref, r, hit);
}

/// Vector tests SingleLeaf() makes for leaf `ref` on this target.
HWY_INLINE uint32_t SingleLeafSteps(uint32_t ref) {
  const uint32_t lanes = uint32_t(hn::Lanes(LeafRowTag()));
  return (LeafTriangleCount(ref) + lanes - 1) / lanes;
}

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_SINGLE_LEAF_INL_H_
