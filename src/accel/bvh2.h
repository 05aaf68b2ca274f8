#pragma once
// The binary BVH the builder produces: 32-byte nodes in a dense depth-first array. Later
// layers collapse it into wide nodes; for now it is also what the scalar traversal walks.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <new>
#include <utility>
#include <vector>

#include "core/bbox.h"
#include "core/huge_pages.h"

namespace lanes {

/// Depth bound of every tree the builder makes (root at depth 0). Traversal stacks are sized
/// from it: an ordered descent pushes at most one entry per level.
inline constexpr int kBvhMaxDepth = 64;

/// Half the surface area of the box [lo, hi] (the SAH's weight), in double so that huge
/// scenes do not overflow; 0 for an empty or NaN box. The builder evaluates its bins the same way.
inline double HalfArea(const float lo[3], const float hi[3]) {
  const double ex = double(hi[0]) - lo[0], ey = double(hi[1]) - lo[1], ez = double(hi[2]) - lo[2];
  if (!(ex >= 0 && ey >= 0 && ez >= 0)) return 0.0;
  return ex * ey + ey * ez + ez * ex;
}

/// One binary node. Interior (count == 0): the left child is the next node in the array,
/// offset is the index of the right child. Leaf (count > 0): triangles [offset, offset + count)
/// of the leaf-ordered triangle arrays.
///
/// 32 bytes = half a 64-byte cache line: lo/offset and hi/count each fill one 16-byte lane
/// group, so a later SIMD kernel loads a node with two aligned 128-bit loads, and two nodes
/// share each line (a parent and its left child, half the time).
struct Bvh2Node {
  float lo[3];
  uint32_t offset;
  float hi[3];
  uint32_t count;

  bool IsLeaf() const { return count > 0; }
  double HalfArea() const { return lanes::HalfArea(lo, hi); }
  BBox Bounds() const { return {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}}; }
  void SetBounds(const BBox& b) {
    lo[0] = b.min.x;
    lo[1] = b.min.y;
    lo[2] = b.min.z;
    hi[0] = b.max.x;
    hi[1] = b.max.y;
    hi[2] = b.max.z;
  }
};
static_assert(sizeof(Bvh2Node) == 32, "Bvh2Node must stay half a cache line");

/// Allocator for the large arrays of a tree and of its build. Two things make builds slow that
/// have nothing to do with the SAH: zero-filling arrays that a parallel loop overwrites anyway,
/// and 4 KiB page faults on first touch. So elements are default-initialised (no zero fill for
/// trivial types), and the storage is HugePageAllocator's (huge pages for large blocks).
template <typename T>
struct TreeAllocator : HugePageAllocator<T> {
  TreeAllocator() = default;
  template <typename U>
  TreeAllocator(const TreeAllocator<U>&) {}

  /// Default-initialises instead of value-initialising, so resize() does not zero-fill.
  template <typename U>
  void construct(U* p) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  template <typename U>
  bool operator==(const TreeAllocator<U>&) const {
    return true;
  }
};

/// A vector of tree data; resize() leaves trivial elements uninitialised.
template <typename T>
using TreeVector = std::vector<T, TreeAllocator<T>>;

/// A built binary tree. nodes[0] is the root when the tree is not empty (no primitives means
/// no nodes). prim_indices lists the primitives in leaf order: a leaf's range indexes it.
struct Bvh2 {
  TreeVector<Bvh2Node> nodes;
  TreeVector<uint32_t> prim_indices;
  int max_depth = 0;  ///< depth of the deepest leaf, root = 0
};

}  // namespace lanes
