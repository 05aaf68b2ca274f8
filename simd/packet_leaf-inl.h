// Per-target leaf tests of a packet: one triangle against all rays at a time, or, for
// leaves few of its rays reach, each ray against all triangles.

#if defined(LANES_SIMD_PACKET_LEAF_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef LANES_SIMD_PACKET_LEAF_INL_H_
#undef LANES_SIMD_PACKET_LEAF_INL_H_
#else
#define LANES_SIMD_PACKET_LEAF_INL_H_
#endif

#include <hwy/highway.h>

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
  const hn::CappedTag<float, K> d;
  const hn::RebindToUnsigned<decltype(d)> du;
  const hn::RebindToSigned<decltype(d)> di;
  using V = hn::Vec<decltype(d)>;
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
      const V p0x = hn::Set(d, cx[0]), p0y = hn::Set(d, cy[0]), p0z = hn::Set(d, cz[0]);
      const V p1x = hn::Set(d, cx[3 * width]), p1y = hn::Set(d, cy[3 * width]),
              p1z = hn::Set(d, cz[3 * width]);
      const V p2x = hn::Set(d, cx[6 * width]), p2y = hn::Set(d, cy[6 * width]),
              p2z = hn::Set(d, cz[6 * width]);
      for (size_t c = 0; c < size_t(K); c += lanes) {
        const V best = hn::Load(d, p->t + c);
        auto active = hn::Le(hn::Load(d, dist + c), Widen(d, best));
        if (!one_class) {
          active = hn::And(active, hn::RebindMask(d, hn::Eq(hn::Load(di, p->shear_class + c),
                                                            hn::Set(di, cls))));
        }
        if (hn::AllFalse(d, active)) continue;
        V t, u, v;
        const auto ok = Watertight(d, active, p0x, p0y, p0z, p1x, p1y, p1z, p2x, p2y, p2z,
                                   hn::Load(d, p->px + c), hn::Load(d, p->py + c),
                                   hn::Load(d, p->pz + c), hn::Load(d, p->sx + c),
                                   hn::Load(d, p->sy + c), hn::Load(d, p->sz + c),
                                   hn::Load(d, p->tnear + c), best, &t, &u, &v);
        if (hn::AllFalse(d, ok)) continue;
        if constexpr (kAny) {
          hn::Store(hn::IfThenElse(ok, hn::Set(d, kNaN), best), d, p->t + c);
          p->occluded |= MaskBits(d, ok) << c;
        } else {
          const auto closer = hn::And(ok, hn::Lt(t, best));
          hn::Store(hn::IfThenElse(closer, t, best), d, p->t + c);
          hn::Store(hn::IfThenElse(closer, u, hn::Load(d, p->u + c)), d, p->u + c);
          hn::Store(hn::IfThenElse(closer, v, hn::Load(d, p->v + c)), d, p->v + c);
          hn::Store(hn::IfThenElse(hn::RebindMask(du, closer), hn::Set(du, prim),
                                   hn::Load(du, p->prim + c)),
                    du, p->prim + c);
          // A hit at exactly the best t so far: the lower primitive id wins, as in the
          // reference. Rare enough for lane-by-lane code.
          const auto tie = hn::And(ok, hn::Eq(t, best));
          if (HWY_UNLIKELY(!hn::AllFalse(d, tie))) {
            alignas(64) float us[kMaxFloatLanes], vs[kMaxFloatLanes];
            hn::Store(u, d, us);
            hn::Store(v, d, vs);
            for (uint32_t bits = MaskBits(d, tie); bits != 0; bits &= bits - 1) {
              const int i = __builtin_ctz(bits);
              if (prim < p->prim[c + i]) {
                p->u[c + i] = us[i];
                p->v[c + i] = vs[i];
                p->prim[c + i] = prim;
              }
            }
          }
        }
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
    SingleHit hit{p->t[l], p->u[l], p->v[l], p->prim[l]};
    const bool any = SingleLeaf<kAny>(blocks, ref, RayOfLane(*p, l), &hit);
    if constexpr (kAny) {
      if (any) {
        p->t[l] = kNaN;
        p->occluded |= 1u << l;
      }
    } else {
      p->t[l] = hit.t;
      p->u[l] = hit.u;
      p->v[l] = hit.v;
      p->prim[l] = hit.prim;
    }
  }
}

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_PACKET_LEAF_INL_H_
