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

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace traverse {

/// A single ray in the subtree under `start` when a node's N boxes fill one vector: the hit
/// children are pushed in the node's order for the ray's octant (farthest first,
/// WideNode::order), compressed into the stack as one vector each for their references and
/// entry distances, and the top is popped. No branch depends on how many children were
/// hit, nor on their distances. Closest hit: updates `hit`, returns false; any hit: returns
/// whether something is hit.
template <int N, bool kAny, bool kFused>
HWY_NOINLINE bool SingleInOctantOrder(const WideNode<N>* nodes, const TriBlock* blocks,
                                      uint32_t start, const PreparedRay& r, SingleHit* hit) {
  const hn::CappedTag<float, N> d;
  const hn::RebindToUnsigned<decltype(d)> du;
  const hn::Rebind<uint8_t, decltype(d)> d8;
  using V = hn::Vec<decltype(d)>;
  const SlabRay<decltype(d), kFused> slabs(d, r);
  const OctantOrder octant = OctantOrderOf(r.near_is_hi);

  // A push stores a whole vector at the top; the capacity bound leaves room for it.
  alignas(64) uint32_t stack_ref[StackCapacity(N, kWideMaxDepth)];
  alignas(64) float stack_dist[StackCapacity(N, kWideMaxDepth)];
  size_t size = 0;
  uint32_t current = start;
  while (true) {
    if (!IsLeafRef(current)) {
      const WideNode<N>& node = nodes[current];
      V t0, t1;
      slabs.Interval(d, node, 0, hn::Set(d, hit->t), &t0, &t1);
      if constexpr (kAny) {
        // Any hit needs no order (the octant's nearest-first measured no faster): slot
        // order, the highest hit slot popped first.
        const auto hits = hn::Le(t0, Widen(d, t1));
        const auto refs = hn::Load(du, node.child);
        hn::StoreU(hn::Compress(refs, hn::RebindMask(du, hits)), du, stack_ref + size);
        PrefetchLeafChildren(du, node, refs, hn::RebindMask(du, hits), blocks);
        size += hn::CountTrue(d, hits);
      } else {
        auto slots = hn::PromoteTo(du, hn::LoadU(d8, node.order[octant.list]));
        if (octant.backwards) slots = hn::Reverse(du, slots);
        const auto by_order = hn::IndicesFromVec(d, slots);
        const V entry = hn::TableLookupLanes(t0, by_order);
        const V exit = Widen(d, t1);
        const auto hits = hn::Le(entry, hn::TableLookupLanes(exit, by_order));
        const auto children = hn::Load(du, node.child);
        const auto refs = hn::TableLookupLanes(children, hn::IndicesFromVec(du, slots));
        hn::StoreU(hn::Compress(refs, hn::RebindMask(du, hits)), du, stack_ref + size);
        // The prefetch takes the hits in slot order, as the node stores its children.
        PrefetchLeafChildren(du, node, children, hn::RebindMask(du, hn::Le(t0, exit)), blocks);
        hn::StoreU(hn::Compress(entry, hits), d, stack_dist + size);
        size += hn::CountTrue(d, hits);
      }
    } else if (SingleLeaf<kAny>(blocks, current, r, hit)) {
      return true;  // any hit
    }
    if constexpr (kAny) {
      if (size == 0) return false;
      current = stack_ref[--size];
    } else {
      // Pop the nearest pending child the closest hit has not ruled out since it was pushed.
      const float cull = WidenScalar(hit->t);
      do {
        if (size == 0) return false;
        --size;
      } while (stack_dist[size] > cull);
      current = stack_ref[size];
    }
  }
}

/// Single-ray traversal of the subtree under `start` (a node or a leaf reference). The
/// walk goes to SingleInOctantOrder when a node's boxes fill one vector
/// (N <= L); otherwise each node's N child boxes are tested N / L vectors at a time and hit
/// children are visited nearest first by entry distance (closest hit) or in slot order (any
/// hit). The rest wait on a stack that an ordered descent bounds by
/// kWideMaxDepth * (N - 1) + N entries.
template <int N, bool kAny>
HWY_NOINLINE bool SingleTraverse(const WideNode<N>* nodes, const TriBlock* blocks, uint32_t start,
                                 const PreparedRay& r, SingleHit* hit) {
  const hn::CappedTag<float, N> d;
  if constexpr (hn::MaxLanes(d) >= size_t(N)) {
    return SlabRay<decltype(d), true>::FusedIsTight(r)
               ? SingleInOctantOrder<N, kAny, true>(nodes, blocks, start, r, hit)
               : SingleInOctantOrder<N, kAny, false>(nodes, blocks, start, r, hit);
  }
  using V = hn::Vec<decltype(d)>;
  const SlabRay<decltype(d), false> slabs(d, r);

  struct Entry {
    uint32_t ref;
    float dist;  // where the ray enters the child's box
  };
  Entry stack[StackCapacity(N, kWideMaxDepth)];
  int size = 0;
  alignas(64) float entry[N];
  uint32_t current = start;
  while (true) {
    if (!IsLeafRef(current)) {
      const WideNode<N>& node = nodes[current];
      const V tmax = hn::Set(d, hit->t);
      uint32_t hit_bits = 0;
      for (size_t i = 0; i < size_t(N); i += hn::Lanes(d)) {
        V t0, t1;
        slabs.Interval(d, node, i, tmax, &t0, &t1);
        hit_bits |= MaskBits(d, hn::Le(t0, Widen(d, t1))) << i;
        hn::Store(t0, d, entry + i);
      }
      // The hit children by their bits, not a compressing store: AVX-512's compress to
      // memory is microcoded on AMD Zen 4, and the scalar walk over two or three set bits
      // costs less than any vector shuffle.
      if (hit_bits != 0) {
        const int first = __builtin_ctz(hit_bits);
        hit_bits &= hit_bits - 1;
        if (hit_bits == 0) {
          current = node.child[first];
          continue;
        }
        if constexpr (kAny) {
          for (; hit_bits != 0; hit_bits &= hit_bits - 1) {
            const int j = __builtin_ctz(hit_bits);
            PrefetchChild(nodes, blocks, node.child[j]);
            stack[size++] = {node.child[j], 0.0f};
          }
          current = node.child[first];
          continue;
        } else {
          // Push the hit children farthest first: an insertion sort into the stack's top,
          // so the nearest ends up on top and is popped right away.
          const int base = size;
          PrefetchChild(nodes, blocks, node.child[first]);
          stack[size++] = {node.child[first], entry[first]};
          for (; hit_bits != 0; hit_bits &= hit_bits - 1) {
            const int j = __builtin_ctz(hit_bits);
            const Entry e{node.child[j], entry[j]};
            PrefetchChild(nodes, blocks, e.ref);
            int b = size++;
            for (; b > base && stack[b - 1].dist < e.dist; --b) stack[b] = stack[b - 1];
            stack[b] = e;
          }
          current = stack[--size].ref;
          continue;
        }
      }
    } else if (SingleLeaf<kAny>(blocks, current, r, hit)) {
      return true;  // any hit
    }
    // Pop the nearest pending child the closest hit has not ruled out since it was pushed.
    if constexpr (kAny) {
      if (size == 0) return false;
      current = stack[--size].ref;
    } else {
      const float cull = WidenScalar(hit->t);
      do {
        if (size == 0) return false;
        --size;
      } while (stack[size].dist > cull);
      current = stack[size].ref;
    }
  }
}

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_SINGLE_WALK_INL_H_
