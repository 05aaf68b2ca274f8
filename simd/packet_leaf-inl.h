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

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_PACKET_LEAF_INL_H_
