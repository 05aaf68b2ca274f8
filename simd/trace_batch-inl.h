// Per-target batch drivers of the traversal kernels: rays set up in packets, walked, and
// their hits written out; single-ray, packet and hybrid kernels for N-wide nodes
// (N = 4, 8, 16) and K-ray packets, whatever the target's lane count. Included once per
// Highway target by the thin traverse_*.cc files through foreach_target.h.

#if defined(LANES_SIMD_TRACE_BATCH_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef LANES_SIMD_TRACE_BATCH_INL_H_
#undef LANES_SIMD_TRACE_BATCH_INL_H_
#else
#define LANES_SIMD_TRACE_BATCH_INL_H_
#endif

#include <hwy/highway.h>

#include <algorithm>

#include "simd/packet-inl.h"
#include "simd/packet_walk-inl.h"
#include "simd/single_walk-inl.h"
#include "simd/traverse_common-inl.h"
#include "simd/traverse_internal.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace traverse {

/// Writes ray i's closest hit (a miss where `hit` holds none) to the request's outputs.
HWY_INLINE void StoreHit(const simd_detail::TraceRequest& q, size_t i, const SingleHit& hit) {
  const bool found = hit.prim != kPaddingPrim;
  q.hits.t[i] = found ? hit.t : kInf;
  q.hits.u[i] = found ? hit.u : 0.0f;
  q.hits.v[i] = found ? hit.v : 0.0f;
  q.hits.prim[i] = hit.prim;
}

/// The single-ray kernel on a batch; `stats` hears of every valid ray and of what its walk
/// visits.
template <int N, bool kAny, class Stats>
void SingleBatch(const simd_detail::TraceRequest& q, Stats stats) {
  const auto* nodes = static_cast<const WideNode<N>*>(q.bvh.nodes);
  // Rays are set up 16 at a time in vectors (the scalar PrepareRay's numbers, bit for bit),
  // then traced one by one: the set-up's divisions and branches cost as much as the walk
  // itself on a small mesh.
  constexpr int kSetUp = 16;
  Packet<kSetUp> p;
  for (size_t begin = 0; begin < q.rays.count; begin += kSetUp) {
    LoadPacket(q.rays, begin, &p);
    const size_t n = std::min<size_t>(kSetUp, q.rays.count - begin);
    for (size_t l = 0; l < n; ++l) {
      const size_t i = begin + l;
      const bool valid = (p.valid >> l & 1u) != 0;
      SingleHit hit{kInf, 0.0f, 0.0f, kPaddingPrim};
      bool done = false;
      if (valid) {
        const PreparedRay r = RayOfLane(p, int(l));
        hit.t = r.tfar;
        stats.Ray();
        done = SingleTraverse<N, kAny>(nodes, q.bvh.blocks, q.bvh.root, r, &hit, stats);
      }
      if constexpr (kAny) {
        q.occluded[i] = done ? 1 : 0;
      } else {
        StoreHit(q, i, hit);
      }
    }
  }
}

template <int N, int K, bool kAny, bool kHybrid>
void PacketBatch(const simd_detail::TraceRequest& q) {
  const auto* nodes = static_cast<const WideNode<N>*>(q.bvh.nodes);
  Packet<K> p;
  for (size_t begin = 0; begin < q.rays.count; begin += K) {
    LoadPacket(q.rays, begin, &p);
    // The hybrid kernel takes rays that point different ways, or cannot be bounded by a
    // frustum, for incoherent ones: it walks them one at a time from the root.
    const int threshold = kHybrid && !p.frustum ? K : q.switch_threshold;
    if (p.octant != kMixedOctants) {
      PacketTraverse<N, K, kAny, kHybrid, true>(nodes, q.bvh.blocks, q.bvh.root, threshold, &p);
    } else if (p.valid != 0) {
      PacketTraverse<N, K, kAny, kHybrid, false>(nodes, q.bvh.blocks, q.bvh.root, threshold, &p);
    }
    const size_t n = std::min<size_t>(K, q.rays.count - begin);
    for (size_t l = 0; l < n; ++l) {
      const size_t i = begin + l;
      if constexpr (kAny) {
        q.occluded[i] = uint8_t((p.occluded >> l) & 1u);
      } else {
        StoreHit(q, i, LaneHit(p, int(l)));
      }
    }
  }
}

/// Every width and query kind of the single-ray kernel, for one dispatch per batch.
template <class Stats>
void SingleKernel(const simd_detail::TraceRequest& q, Stats stats) {
  switch (q.bvh.width) {
    case 4:
      return q.any_hit ? SingleBatch<4, true>(q, stats) : SingleBatch<4, false>(q, stats);
    case 8:
      return q.any_hit ? SingleBatch<8, true>(q, stats) : SingleBatch<8, false>(q, stats);
    default:
      return q.any_hit ? SingleBatch<16, true>(q, stats) : SingleBatch<16, false>(q, stats);
  }
}

/// Every width and query kind of the K-ray packet (or hybrid) kernel.
template <int K, bool kHybrid>
void PacketKernel(const simd_detail::TraceRequest& q) {
  switch (q.bvh.width) {
    case 4:
      return q.any_hit ? PacketBatch<4, K, true, kHybrid>(q) : PacketBatch<4, K, false, kHybrid>(q);
    case 8:
      return q.any_hit ? PacketBatch<8, K, true, kHybrid>(q) : PacketBatch<8, K, false, kHybrid>(q);
    default:
      return q.any_hit ? PacketBatch<16, K, true, kHybrid>(q)
                       : PacketBatch<16, K, false, kHybrid>(q);
  }
}

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_TRACE_BATCH_INL_H_
