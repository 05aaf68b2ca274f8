#pragma once
// Statistics policies of the traversal walks (simd/single_walk-inl.h, packet_walk-inl.h):
// hooks a walk calls at every ray, node and leaf it visits. The default one counts nothing
// and compiles away; the counting one feeds `lanes trace --stats`. Internal to simd/.

#include <cstdint>

#include "simd/traverse.h"
#include "simd/wide_bvh_layout.h"

namespace lanes::simd_detail {

/// Counts nothing: the walks' hooks are empty inline calls.
struct NoWalkStats {
  /// Whether the walk must decide boxes exactly as the scalar reference does (SlabRay's
  /// reference form) rather than by the fastest conservative test.
  static constexpr bool kReferenceBoxes = false;

  void Ray() const {}
  void Node() const {}
  void Leaf(uint32_t /*ref*/) const {}
};

/// Adds what the walks visit to `counts`: rays walked, interior nodes whose child boxes were
/// tested, leaves whose triangles were tested, and those triangles (padding not counted).
/// Its walks decide boxes as the reference does, so that the counts are a property of the
/// tree and the rays, not of the target's last-bit rounding in the fused slab form.
struct CountingWalkStats {
  static constexpr bool kReferenceBoxes = true;
  TraceCounts* counts;

  void Ray() const { ++counts->rays; }
  void Node() const { ++counts->nodes; }
  void Leaf(uint32_t ref) const {
    ++counts->leaves;
    counts->triangles += LeafTriangleCount(ref);
  }
};

}  // namespace lanes::simd_detail
