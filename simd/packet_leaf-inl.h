// Per-target leaf tests of a packet: one triangle against all rays at a time, or, for
// leaves few of its rays reach, each ray against all triangles.

#if defined(LANES_SIMD_PACKET_LEAF_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef LANES_SIMD_PACKET_LEAF_INL_H_
#undef LANES_SIMD_PACKET_LEAF_INL_H_
#else
#define LANES_SIMD_PACKET_LEAF_INL_H_
#endif

#include <hwy/highway.h>

#include "simd/hit_epilog-inl.h"
#include "simd/packet-inl.h"
#include "simd/packet_frustum-inl.h"
#include "simd/single_leaf-inl.h"
#include "simd/traverse_common-inl.h"
#include "simd/triangle_test-inl.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace traverse {

/// The packet against each triangle of a leaf named in `triangles` (bit k: triangle k) in
/// turn, the rays in the lanes: once per shear
/// class its rays use (one, for coherent rays), each triangle's corners broadcast in that
/// class's axis order. `dist` holds each ray's entry distance into the leaf (NaN: it did
/// not enter); chunks of lanes that no ray needs are skipped.
template <int K, bool kAny>
HWY_INLINE void PacketLeaf(const TriBlock* blocks, uint32_t ref, uint32_t triangles, const float* dist,
                           Packet<K>* p) {
  using D = hn::CappedTag<float, K>;
  const D d;
  const hn::RebindToSigned<D> di;
  using V = hn::Vec<D>;
  const size_t lanes = hn::Lanes(d);
  const bool one_class = (p->classes & (p->classes - 1)) == 0;
  const uint32_t width = LeafLanes(ref);
  const float* rows = LeafRow(blocks, ref, 0);
  for (; triangles != 0; triangles &= triangles - 1) {
    const uint32_t k = uint32_t(__builtin_ctz(triangles));
    const uint32_t prim = LeafPrim(blocks, ref, k);
    for (uint32_t classes = p->classes; classes != 0; classes &= classes - 1) {
      const int cls = __builtin_ctz(classes);
      const float* cx = rows + width * kShearAxes[cls][0] + k;
      const float* cy = rows + width * kShearAxes[cls][1] + k;
      const float* cz = rows + width * kShearAxes[cls][2] + k;
      const TriangleCorners<D> tri = {
          {hn::Set(d, cx[0]), hn::Set(d, cy[0]), hn::Set(d, cz[0])},
          {hn::Set(d, cx[3 * width]), hn::Set(d, cy[3 * width]), hn::Set(d, cz[3 * width])},
          {hn::Set(d, cx[6 * width]), hn::Set(d, cy[6 * width]), hn::Set(d, cz[6 * width])}};
      for (size_t c = 0; c < size_t(K); c += lanes) {
        const V best = hn::Load(d, p->t + c);
        auto active = hn::Le(hn::Load(d, dist + c), Widen(d, best));
        if (!one_class) {
          active = hn::And(active, hn::RebindMask(d, hn::Eq(hn::Load(di, p->shear_class + c),
                                                            hn::Set(di, cls))));
        }
        if (hn::AllFalse(d, active)) continue;
        const TriangleRay<D> ray = {
            {hn::Load(d, p->px + c), hn::Load(d, p->py + c), hn::Load(d, p->pz + c)},
            {hn::Load(d, p->sx + c), hn::Load(d, p->sy + c), hn::Load(d, p->sz + c)},
            hn::Load(d, p->tnear + c)};
        HitEpilog<kAny>::Lanes(d, Watertight(d, active, ray, tri, best), best, prim, c, p);
      }
    }
    if (kAny && p->occluded == p->valid) return;
  }
}

/// The leaf for each of the `active` rays alone, its triangles in the lanes (SingleLeaf):
/// for leaves that few of the packet's rays reach.
template <int K, bool kAny>
HWY_INLINE void SparseLeaf(const TriBlock* blocks, uint32_t ref, uint32_t active, Packet<K>* p) {
  for (; active != 0; active &= active - 1) {
    const int l = __builtin_ctz(active);
    SingleHit hit = LaneHit(*p, l);
    const bool done = SingleLeaf<kAny>(blocks, ref, RayOfLane(*p, l), &hit);
    HitEpilog<kAny>::Lane(done, hit, l, p);
  }
}

/// The packet's `active` rays against triangle leaf `ref`: the triangles its frustum leaves
/// (one-octant packets), one triangle against all rays at a time (PacketLeaf) or, when few
/// rays are left, each ray against all of them (SparseLeaf), whichever takes fewer vector
/// tests. Returns false if the frustum culled every triangle (nothing was tested).
template <int K, bool kAny, bool kOneOctant>
HWY_INLINE bool PacketTriangles(const TriBlock* blocks, uint32_t ref, uint32_t active,
                                const float* dist, Packet<K>* p) {
  const size_t lanes = hn::Lanes(hn::CappedTag<float, K>());
  const uint32_t count = LeafTriangleCount(ref);
  uint32_t triangles = count >= 32 ? ~0u : (1u << count) - 1;
  if constexpr (kOneOctant) {
    if (p->frustum) {
      triangles = FrustumTriangles(blocks, ref, p->octant, *p);
      if (triangles == 0) return false;
    }
  }
  // Vector tests either way: per ray, one per vector of the leaf's rows; per triangle,
  // one per vector of the packet's lanes.
  if (uint32_t(__builtin_popcount(active)) * SingleLeafSteps(ref) <
      uint32_t(__builtin_popcount(triangles)) * uint32_t(size_t(K) / lanes)) {
    // Few rays left: one vector test per ray and block beats one per triangle.
    SparseLeaf<K, kAny>(blocks, ref, active, p);
  } else {
    PacketLeaf<K, kAny>(blocks, ref, triangles, dist, p);
  }
  return true;
}

/// The packet against each shape of leaf `ref` (header `header`) in turn: each ray that
/// entered the leaf (`dist`, as PacketLeaf) tested alone in double precision
/// (IntersectShape), the lanes' hits then going through the epilog a vector at a time.
template <int K, bool kAny>
HWY_NOINLINE void PacketShapes(const TriBlock* blocks, uint32_t ref, const ShapeLeafHeader& header,
                               const float* dist, Packet<K>* p) {
  using D = hn::CappedTag<float, K>;
  const D d;
  const size_t lanes = hn::Lanes(d);
  alignas(64) float ts[K], us[K], vs[K];
  for (uint32_t k = 0; k < header.shape_count; ++k) {
    const ShapeRecord shape = LeafShape(blocks, ref, header, k);
    for (size_t c = 0; c < size_t(K); c += lanes) {
      const hn::Vec<D> best = hn::Load(d, p->t + c);
      const auto active = hn::Le(hn::Load(d, dist + c), Widen(d, best));
      if (hn::AllFalse(d, active)) continue;
      for (size_t l = c; l < c + lanes; ++l) ts[l] = kNaN;
      for (uint32_t bits = MaskBits(d, active); bits != 0; bits &= bits - 1) {
        const size_t l = c + size_t(__builtin_ctz(bits));
        const float org[3] = {p->ox[l], p->oy[l], p->oz[l]};
        const float inv[3] = {p->ix[l], p->iy[l], p->iz[l]};
        const ShapeRay ray = ShapeRayOf(org, inv);
        simd_detail::ShapeHitParams h;
        if (simd_detail::IntersectShape(shape, ray.o, ray.d, p->tnear[l], p->t[l], &h)) {
          ts[l] = h.t;
          us[l] = h.u;
          vs[l] = h.v;
        }
      }
      LaneHits<D> h;
      h.t = hn::Load(d, ts + c);
      h.u = hn::Load(d, us + c);
      h.v = hn::Load(d, vs + c);
      h.hit = hn::Not(hn::IsNaN(h.t));
      HitEpilog<kAny>::Lanes(d, h, best, shape.prim, c, p);
    }
    if (kAny && p->occluded == p->valid) return;
  }
}

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_PACKET_LEAF_INL_H_
