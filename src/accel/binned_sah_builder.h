#pragma once
// Top-down binned SAH construction (Wald 2007, "On fast construction of SAH-based bounding
// volume hierarchies"). The builder sees only per-primitive boxes and centroids, never mesh
// types, so any primitive kind can reuse it.

#include <cstddef>
#include <cstdint>
#include <span>

#include "accel/bvh2.h"
#include "core/bbox.h"
#include "core/vec.h"

namespace lanes {

/// Knobs of the binned SAH build. The defaults are the ones the facade uses.
struct BinnedSahConfig {
  /// Bins along the longest centroid axis; at most kMaxBins.
  int bin_count = 16;
  /// Leaves hold at most this many primitives (a split is forced above it), unless more than
  /// max_leaf_size * 2^max_depth primitives make that impossible.
  uint32_t max_leaf_size = 8;
  /// Nodes of at most this many primitives become leaves without binning (0: off). A
  /// consumer that merges every subtree this small into one leaf anyway (the wide collapse)
  /// then gets the same tree without paying for the levels it would flatten again.
  uint32_t leaf_threshold = 0;
  /// SAH cost of one traversal step and of one primitive test.
  double traversal_cost = 1.0;
  double intersection_cost = 1.0;
  /// Nodes with more primitives than this bin with tbb::parallel_reduce.
  size_t parallel_binning_threshold = size_t{64} * 1024;
  /// Nodes with more primitives than this build their children as parallel tasks.
  size_t task_threshold = size_t{4} * 1024;
  /// No leaf is deeper than this (root = 0); at most kBvhMaxDepth. Splits turn to halving
  /// early enough that leaves still reach max_leaf_size within the bound.
  int max_depth = kBvhMaxDepth;

  static constexpr int kMaxBins = 64;
};

/// Builds a binary BVH over primitives [0, boxes.size()). centroids[i] is the finite point
/// primitive i is binned by (for triangles, the vertex mean). Every primitive lands in exactly
/// one leaf, also those with an empty box (they then add nothing to any node's bounds). Parallel in
/// the current oneTBB arena; the tree is bit-identical for any thread count.
Bvh2 BuildBinnedSah(std::span<const BBox> boxes, std::span<const Vec3> centroids,
                    const BinnedSahConfig& config = {});

}  // namespace lanes
