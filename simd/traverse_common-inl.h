// Per-target helpers every traversal kernel uses: the interval widening of the box tests,
// masks as bits, and the prefetches of children that wait on a stack. Included once per
// Highway target (the per-target include guard below) by the other traversal -inl.h files.

#if defined(LANES_SIMD_TRAVERSE_COMMON_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef LANES_SIMD_TRAVERSE_COMMON_INL_H_
#undef LANES_SIMD_TRAVERSE_COMMON_INL_H_
#else
#define LANES_SIMD_TRAVERSE_COMMON_INL_H_
#endif

#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "simd/ray_prep.h"
#include "simd/traverse.h"
#include "simd/traverse_internal.h"
#include "simd/wide_bvh_layout.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace traverse {

namespace hn = hwy::HWY_NAMESPACE;
using lanes::kWideMaxDepth;
using simd_detail::PreparedRay;
using simd_detail::StackCapacity;

inline constexpr float kInf = std::numeric_limits<float>::infinity();
inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// 2 gamma(3), as WidenDistance() in bvh_traversal.h.
inline constexpr float kWidenRelative = 2.0f * (3.0f * 0x1.0p-24f) / (1.0f - 3.0f * 0x1.0p-24f);
// Float lanes of the widest vector of this target: the size of lane scratch arrays.
inline constexpr size_t kMaxFloatLanes = HWY_MAX_BYTES / sizeof(float);

HWY_INLINE float WidenScalar(float t) { return t + std::fabs(t) * kWidenRelative; }

template <class D, class V = hn::Vec<D>>
HWY_INLINE V Widen(D d, V t) {
  // One rounding less than the scalar form, which only makes it tighter by an ulp of a
  // bound that is 6 ulps wide: still conservative.
  return hn::MulAdd(hn::Abs(t), hn::Set(d, kWidenRelative), t);
}

/// The mask as bits, lane 0 lowest (at most 16 lanes here).
template <class D>
HWY_INLINE uint32_t MaskBits(D d, hn::Mask<D> m) {
  uint8_t bytes[8] = {0};
  hn::StoreMaskBits(d, m, bytes);
  uint32_t bits;
  std::memcpy(&bits, bytes, sizeof(bits));
  return bits;
}

/// Starts fetching a child that waits on the stack, so that its cache misses overlap with the
/// work on its nearer siblings (the memory-bound case: trees far larger than the caches).
template <int N>
HWY_INLINE void PrefetchChild(const WideNode<N>* nodes, const TriBlock* blocks, uint32_t ref) {
  const char* p;
  size_t bytes;
  if (IsLeafRef(ref)) {
    p = reinterpret_cast<const char*>(blocks + LeafFirstBlock(ref));
    bytes = LeafBlocks(ref) * sizeof(TriBlock);
  } else {
    p = reinterpret_cast<const char*>(nodes + ref);
    bytes = sizeof(WideNode<N>);
  }
  for (size_t offset = 0; offset < bytes; offset += 64) hwy::Prefetch(p + offset);
}

/// Starts fetching the first line of every leaf among `node`'s children in `hit` (slot
/// order) as soon as the node is tested: on large meshes a leaf's rows are rarely cached, and
/// the first load of them was the single-ray walk's longest stall (perf annotate).
/// Prefetching hit interior nodes as well, or a fixed two leaves without a branch, costs
/// more than it saves, and a second line a leaf gains nothing. `children` is the node's
/// child row as loaded.
template <int N, class DU>
HWY_INLINE void PrefetchLeafChildren(DU du, const WideNode<N>& node, hn::Vec<DU> children,
                                     hn::Mask<DU> hit, const TriBlock* blocks) {
  const auto leaves =
      hn::And(hit, hn::Ne(hn::And(children, hn::Set(du, kLeafBit)), hn::Zero(du)));
  for (uint32_t bits = MaskBits(du, leaves); bits != 0; bits &= bits - 1) {
    hwy::Prefetch(blocks + LeafFirstBlock(node.child[__builtin_ctz(bits)]));
  }
}

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_TRAVERSE_COMMON_INL_H_
