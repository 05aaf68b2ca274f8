#pragma once
// The builder's node pool: subtrees of the parallel task levels land wherever their builds
// asked for slots and are linked through TaskLinks; Compact() copies the pool into the dense
// depth-first array the tree keeps. Private to src/accel (binned_sah_builder.cc).

#include <oneapi/tbb/concurrent_vector.h>

#include <cstdint>

#include "accel/bvh2.h"

namespace lanes::sah_detail {

// Subtrees with more nodes than this are compacted as parallel tasks.
constexpr uint32_t kCompactTaskNodes = 8 * 1024;

// While building, an interior node above the task threshold has this flag as its count and
// the index of its TaskLink as its offset. The serial blocks below are dense and depth-first
// (interior nodes: count 0, offset the right child's pool slot; leaves: their primitive
// count), and Compact() only shifts their offsets.
constexpr uint32_t kInteriorFlag = 0x80000000u;

struct SubtreeInfo {
  uint32_t nodes = 0;
  int depth = 0;
};

// A finished subtree of the task levels: where its root landed in the pool.
struct PlacedSubtree {
  uint32_t slot = 0;
  SubtreeInfo info;
};

// The children of an interior node of the task levels, which land in the pool wherever their
// builds asked for slots.
struct TaskLink {
  uint32_t left_slot, right_slot;
  uint32_t left_nodes;
};

// Copies a dense depth-first block of `count` nodes from `src` to `dst`, whose first node
// lies `shift` slots after `src`'s: interior nodes' right-child offsets move with it.
inline void MoveBlock(const Bvh2Node* src, uint32_t count, uint32_t shift, Bvh2Node* dst) {
  for (uint32_t k = 0; k < count; ++k) {
    Bvh2Node d = src[k];
    if (d.count == 0) d.offset += shift;  // modulo 2^32, like the sums it is added to
    dst[k] = d;
  }
}

/// Copies the pool's subtree rooted at `slot` (`subtree_nodes` nodes) into `dense` from `dst`
/// on, depth-first, renumbering right-child offsets; large subtrees in parallel tasks.
void Compact(const Bvh2Node* pool, const tbb::concurrent_vector<TaskLink>& links, Bvh2Node* dense,
             uint32_t slot, uint32_t dst, uint32_t subtree_nodes);

}  // namespace lanes::sah_detail
