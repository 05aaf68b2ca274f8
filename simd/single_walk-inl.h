// Per-target single-ray walk of a wide BVH: a node's children in the lanes, the hit ones
// pushed on a stack in an order that visits the nearest first.

#if defined(LANES_SIMD_SINGLE_WALK_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef LANES_SIMD_SINGLE_WALK_INL_H_
#undef LANES_SIMD_SINGLE_WALK_INL_H_
#else
#define LANES_SIMD_SINGLE_WALK_INL_H_
#endif

#include <hwy/highway.h>

#include "simd/single_leaf-inl.h"
#include "simd/slab_test-inl.h"
#include "simd/traverse_common-inl.h"
#include "simd/walk_stats.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace traverse {

using simd_detail::CountingWalkStats;
using simd_detail::NoWalkStats;

/// The single-ray walk's stack: pending children and the distances at which the ray enters
/// their boxes (unused by any-hit walks). An ordered descent pushes at most N - 1 siblings
/// a level, and a push may store a whole vector at the top: StackCapacity() bounds both.
/// Its size is a local of the walk, passed to the helpers by pointer, which keeps it in a
/// register once they are inlined (a member of the arrays' struct would go through memory).
template <int N>
struct SingleStack {
  alignas(64) uint32_t ref[StackCapacity(N, kWideMaxDepth)];
  alignas(64) float dist[StackCapacity(N, kWideMaxDepth)];
};

/// Pushes the children of `node` that the ray enters, when the node's N boxes fill one
/// vector: in the node's order for the ray's octant (farthest first, WideNode::order) for
/// closest hits, in slot order for any hit (which needs no order), compressed into the stack
/// as one vector each for their references and entry distances. No branch depends on how
/// many children were hit, nor on their distances.
template <int N, bool kAny, class D, class Slabs>
HWY_INLINE void PushInOctantOrder(D d, const Slabs& slabs, OctantOrder octant,
                                  const WideNode<N>& node, const TriBlock* blocks, float tmax,
                                  SingleStack<N>* stack, size_t* size) {
  const hn::RebindToUnsigned<D> du;
  const hn::Rebind<uint8_t, D> d8;
  using V = hn::Vec<D>;
  V t0, t1;
  slabs.Interval(d, node, 0, hn::Set(d, tmax), &t0, &t1);
  if constexpr (kAny) {
    const auto hits = hn::Le(t0, slabs.WidenExit(d, t1));
    const auto refs = hn::Load(du, node.child);
    hn::StoreU(hn::Compress(refs, hn::RebindMask(du, hits)), du, stack->ref + *size);
    PrefetchLeafChildren(du, node, refs, hn::RebindMask(du, hits), blocks);
    *size += hn::CountTrue(d, hits);
  } else {
    auto slots = hn::PromoteTo(du, hn::LoadU(d8, node.order[octant.list]));
    if (octant.backwards) slots = hn::Reverse(du, slots);
    const auto by_order = hn::IndicesFromVec(d, slots);
    const V entry = hn::TableLookupLanes(t0, by_order);
    const V exit = slabs.WidenExit(d, t1);
    const auto hits = hn::Le(entry, hn::TableLookupLanes(exit, by_order));
    const auto children = hn::Load(du, node.child);
    const auto refs = hn::TableLookupLanes(children, hn::IndicesFromVec(du, slots));
    hn::StoreU(hn::Compress(refs, hn::RebindMask(du, hits)), du, stack->ref + *size);
    // The prefetch takes the hits in slot order, as the node stores its children.
    PrefetchLeafChildren(du, node, children, hn::RebindMask(du, hn::Le(t0, exit)), blocks);
    hn::StoreU(hn::Compress(entry, hits), d, stack->dist + *size);
    *size += hn::CountTrue(d, hits);
  }
}

/// Tests the N child boxes of `node` N / Lanes(d) vectors at a time, when they do not fill
/// one, and picks the child to visit next: the nearest hit one by entry distance (closest
/// hit) or the lowest hit slot (any hit), the other hit ones pushed (closest hit: farthest
/// first, so that the nearest is popped first). Returns false if no child is hit.
template <int N, bool kAny, class D, class Slabs>
HWY_INLINE bool DescendNearestFirst(D d, const Slabs& slabs, const WideNode<N>* nodes,
                                    const WideNode<N>& node, const TriBlock* blocks, float tmax,
                                    SingleStack<N>* stack, size_t* size, uint32_t* next) {
  using V = hn::Vec<D>;
  alignas(64) float entry[N];
  const V tmax_v = hn::Set(d, tmax);
  uint32_t hit_bits = 0;
  for (size_t i = 0; i < size_t(N); i += hn::Lanes(d)) {
    V t0, t1;
    slabs.Interval(d, node, i, tmax_v, &t0, &t1);
    hit_bits |= MaskBits(d, hn::Le(t0, slabs.WidenExit(d, t1))) << i;
    hn::Store(t0, d, entry + i);
  }
  // The hit children by their bits, not a compressing store: AVX-512's compress to memory
  // is microcoded on AMD Zen 4, and the scalar walk over two or three set bits costs less
  // than any vector shuffle.
  if (hit_bits == 0) return false;
  const int first = __builtin_ctz(hit_bits);
  hit_bits &= hit_bits - 1;
  if (hit_bits == 0) {
    *next = node.child[first];
    return true;
  }
  if constexpr (kAny) {
    for (; hit_bits != 0; hit_bits &= hit_bits - 1) {
      const int j = __builtin_ctz(hit_bits);
      PrefetchChild(nodes, blocks, node.child[j]);
      stack->ref[(*size)++] = node.child[j];
    }
    *next = node.child[first];
  } else {
    // An insertion sort into the stack's top, so the nearest ends up on top.
    const size_t base = *size;
    PrefetchChild(nodes, blocks, node.child[first]);
    stack->ref[*size] = node.child[first];
    stack->dist[(*size)++] = entry[first];
    for (; hit_bits != 0; hit_bits &= hit_bits - 1) {
      const int j = __builtin_ctz(hit_bits);
      const uint32_t ref = node.child[j];
      const float dist = entry[j];
      PrefetchChild(nodes, blocks, ref);
      size_t b = (*size)++;
      for (; b > base && stack->dist[b - 1] < dist; --b) {
        stack->ref[b] = stack->ref[b - 1];
        stack->dist[b] = stack->dist[b - 1];
      }
      stack->ref[b] = ref;
      stack->dist[b] = dist;
    }
    *next = stack->ref[--*size];
  }
  return true;
}

/// The single-ray walk of the subtree under `start` (a node or a leaf reference). kOneVector
/// (a node's N boxes fill one vector of the target): every node's hit children go on the
/// stack in octant order and the top is popped (PushInOctantOrder); else the nearest hit
/// child is visited next and the others wait (DescendNearestFirst). kFused picks SlabRay's
/// form. `stats` hears of every node and leaf visited. Closest hit: updates `hit`, returns
/// false; any hit: returns whether something is hit.
template <int N, bool kAny, bool kFused, class Stats>
HWY_NOINLINE bool SingleWalk(const WideNode<N>* nodes, const TriBlock* blocks, uint32_t start,
                             const PreparedRay& r, SingleHit* hit, Stats stats) {
  const hn::CappedTag<float, N> d;
  constexpr bool kOneVector = hn::MaxLanes(d) >= size_t(N);
  const SlabRay<decltype(d), kFused> slabs(d, r);
  const OctantOrder octant = OctantOrderOf(r.near_is_hi);
  SingleStack<N> stack;
  size_t size = 0;
  uint32_t current = start;
  while (true) {
    if (!IsLeafRef(current)) {
      stats.Node();
      const WideNode<N>& node = nodes[current];
      if constexpr (kOneVector) {
        PushInOctantOrder<N, kAny>(d, slabs, octant, node, blocks, hit->t, &stack,
                                   &size);
      } else if (DescendNearestFirst<N, kAny>(d, slabs, nodes, node, blocks, hit->t, &stack,
                                              &size, &current)) {
        continue;
      }
    } else {
      stats.Leaf(current);
      if (SingleLeaf<kAny>(blocks, current, r, hit)) return true;  // any hit
    }
    if constexpr (kAny) {
      if (size == 0) return false;
      current = stack.ref[--size];
    } else {
      // Pop the nearest pending child the closest hit has not ruled out since it was pushed.
      const float cull = WidenScalar(hit->t);
      do {
        if (size == 0) return false;
        --size;
      } while (stack.dist[size] > cull);
      current = stack.ref[size];
    }
  }
}

/// Single-ray traversal of the subtree under `start`: SingleWalk with the fused slab form
/// where it is tight for the ray and a node fills one vector (the chunked test keeps the
/// reference's form, and so does a Stats policy that asks for the reference's boxes).
template <int N, bool kAny, class Stats = NoWalkStats>
HWY_INLINE bool SingleTraverse(const WideNode<N>* nodes, const TriBlock* blocks, uint32_t start,
                               const PreparedRay& r, SingleHit* hit, Stats stats = {}) {
  const hn::CappedTag<float, N> d;
  if constexpr (hn::MaxLanes(d) >= size_t(N) && !Stats::kReferenceBoxes) {
    if (SlabRay<decltype(d), true>::FusedIsTight(r)) {
      return SingleWalk<N, kAny, true>(nodes, blocks, start, r, hit, stats);
    }
  }
  return SingleWalk<N, kAny, false>(nodes, blocks, start, r, hit, stats);
}

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_SINGLE_WALK_INL_H_
