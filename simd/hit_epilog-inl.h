// Per-target hit bookkeeping of every traversal kernel: what a triangle test's hits do to
// the best hits so far, for closest-hit and any-hit queries alike, in one place (after the
// role of Embree's intersector epilogs). The tie-break is the reference's: of hits at
// exactly the same t the lowest primitive id wins, so every kernel returns the same hits.

#if defined(LANES_SIMD_HIT_EPILOG_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef LANES_SIMD_HIT_EPILOG_INL_H_
#undef LANES_SIMD_HIT_EPILOG_INL_H_
#else
#define LANES_SIMD_HIT_EPILOG_INL_H_
#endif

#include <hwy/highway.h>

#include "simd/packet-inl.h"
#include "simd/traverse_common-inl.h"
#include "simd/triangle_test-inl.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace traverse {

/// Whether a hit at `t` on `prim` replaces the best one so far at `best_t` on `best_prim`.
HWY_INLINE bool Replaces(float t, uint32_t prim, float best_t, uint32_t best_prim) {
  return t < best_t || (t == best_t && prim < best_prim);
}

/// Best hit so far of one ray: t starts at tfar, prim at kPaddingPrim (no hit).
struct SingleHit {
  float t, u, v;
  uint32_t prim;
};

/// Lane l's best hit so far, for the single-ray code a packet hands the lane to.
template <int K>
HWY_INLINE SingleHit LaneHit(const Packet<K>& p, int l) {
  return {p.t[l], p.u[l], p.v[l], p.prim[l]};
}

/// The bookkeeping after a triangle test. kAny: any hit ends the ray's query (a packet lane
/// that is done gets t = NaN, which every later interval test fails, and its occluded bit);
/// else a hit replaces the best so far by Replaces().
template <bool kAny>
struct HitEpilog {
  /// One ray against a triangle in each lane; prim_of(i) is lane i's primitive id. Returns
  /// whether the ray's query is done (kAny and something was hit).
  template <class D, class PrimOf>
  static HWY_INLINE bool OneRay(D d, const LaneHits<D>& h, PrimOf prim_of, SingleHit* best) {
    if (hn::AllFalse(d, h.hit)) return false;
    if constexpr (kAny) {
      return true;
    } else {
      alignas(64) float ts[kMaxFloatLanes], us[kMaxFloatLanes], vs[kMaxFloatLanes];
      hn::Store(h.t, d, ts);
      hn::Store(h.u, d, us);
      hn::Store(h.v, d, vs);
      for (uint32_t bits = MaskBits(d, h.hit); bits != 0; bits &= bits - 1) {
        const int i = __builtin_ctz(bits);
        const uint32_t prim = prim_of(uint32_t(i));
        if (Replaces(ts[i], prim, best->t, best->prim)) *best = {ts[i], us[i], vs[i], prim};
      }
      return false;
    }
  }

  /// Packet lanes [c, c + Lanes(d)) against one triangle `prim`; `best` is their t as
  /// loaded for the test.
  template <class D, int K>
  static HWY_INLINE void Lanes(D d, const LaneHits<D>& h, hn::Vec<D> best, uint32_t prim, size_t c,
                               Packet<K>* p) {
    if (hn::AllFalse(d, h.hit)) return;
    if constexpr (kAny) {
      hn::Store(hn::IfThenElse(h.hit, hn::Set(d, kNaN), best), d, p->t + c);
      p->occluded |= MaskBits(d, h.hit) << c;
    } else {
      const hn::RebindToUnsigned<D> du;
      const auto closer = hn::And(h.hit, hn::Lt(h.t, best));
      hn::Store(hn::IfThenElse(closer, h.t, best), d, p->t + c);
      hn::Store(hn::IfThenElse(closer, h.u, hn::Load(d, p->u + c)), d, p->u + c);
      hn::Store(hn::IfThenElse(closer, h.v, hn::Load(d, p->v + c)), d, p->v + c);
      hn::Store(hn::IfThenElse(hn::RebindMask(du, closer), hn::Set(du, prim),
                               hn::Load(du, p->prim + c)),
                du, p->prim + c);
      // Hits at exactly the best t so far: rare enough for lane-by-lane code.
      const auto tie = hn::And(h.hit, hn::Eq(h.t, best));
      if (HWY_UNLIKELY(!hn::AllFalse(d, tie))) {
        alignas(64) float us[kMaxFloatLanes], vs[kMaxFloatLanes];
        hn::Store(h.u, d, us);
        hn::Store(h.v, d, vs);
        for (uint32_t bits = MaskBits(d, tie); bits != 0; bits &= bits - 1) {
          const int i = __builtin_ctz(bits);
          if (Replaces(p->t[c + i], prim, p->t[c + i], p->prim[c + i])) {
            p->u[c + i] = us[i];
            p->v[c + i] = vs[i];
            p->prim[c + i] = prim;
          }
        }
      }
    }
  }

  /// Packet lane l's query finished by single-ray code: `done` is what that code returned
  /// (kAny: something was hit), `hit` the lane's best hit it updated (closest hit).
  template <int K>
  static HWY_INLINE void Lane(bool done, const SingleHit& hit, int l, Packet<K>* p) {
    if constexpr (kAny) {
      if (done) {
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
};

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_HIT_EPILOG_INL_H_
