// The collapse's three steps on their own: CollapseNodes (nodes and leaf ranges),
// PackLeafBlocks (the leaves' triangles from a copy or from the meshes) and MeasureWideBvh
// (the figures), and that together they are CollapseBvh.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <vector>

#include "accel/bvh_stats.h"
#include "accel/leaf_packing.h"
#include "accel/wide_bvh.h"
#include "simd/wide_bvh_layout.h"
#include "tests/wide_test_scenes.h"

namespace lanes {
namespace {

using namespace wide_testing;

/// A builder told to keep big leaves, so the collapse splits some (more than 16 triangles).
BinnedSahConfig BigLeaves() {
  BinnedSahConfig config;
  config.max_leaf_size = 100;
  config.traversal_cost = 60.0;
  return config;
}

RangeBoundsFn BoundsFrom(const LeafTriangles& tris) {
  return [&tris](uint32_t first, uint32_t count, float lo[3], float hi[3]) {
    LeafRangeBounds(LeafSource(tris), first, count, lo, hi);
  };
}

// Every leaf reference in the nodes, with the depth of the leaf.
void CollectLeafRefs(const WideBvh& w, uint32_t ref, int depth, std::vector<std::pair<uint32_t, int>>* out) {
  if (ref == kEmptyChild) return;
  if (IsLeafRef(ref)) {
    out->push_back({ref, depth});
    return;
  }
  // From the storage's first byte (child refs after the 6 N bounds), for every width.
  const unsigned char* node = reinterpret_cast<const unsigned char*>(w.node_storage.data()) + size_t(ref) * w.NodeBytes();
  uint32_t child[16];
  std::memcpy(child, node + 24 * w.width, 4 * w.width);
  for (int k = 0; k < w.width; ++k) CollectLeafRefs(w, child[k], depth + 1, out);
}

TEST(WideCollapse, LeafRangesHoldEveryTriangleOnceInPlacedBlocks) {
  const MeshSoA soup = RandomSoup(6000, 41);
  const MeshSoA* list[] = {&soup};
  for (const BinnedSahConfig& config : {BinnedSahConfig{}, BigLeaves()}) {
    const BinaryScene binary = BuildBinary(list, config);
    for (int width : kWideWidths) {
      const CollapsedTree tree = CollapseNodes(binary.bvh, CollapseOptions{width}, BoundsFrom(binary.tris));
      EXPECT_TRUE(tree.bvh.blocks.empty());
      // Blocks placed one leaf after another from block 1 on.
      uint32_t next_block = 1;
      std::vector<int> seen(soup.TriangleCount(), 0);
      std::map<uint32_t, LeafRange> by_block;
      for (const LeafRange& leaf : tree.leaves) {
        ASSERT_GE(leaf.count, 1u);
        ASSERT_LE(leaf.count, kMaxLeafTriangles);
        EXPECT_EQ(leaf.block, next_block) << width;
        next_block += (leaf.count + kTriBlockSize - 1) / kTriBlockSize;
        for (uint32_t j = leaf.first; j < leaf.first + leaf.count; ++j) ++seen[j];
        by_block[leaf.block] = leaf;
      }
      EXPECT_EQ(tree.block_count, next_block) << width;
      EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), std::ptrdiff_t(seen.size())) << width;
      // Each leaf reference names one range, by its first block and count.
      std::vector<std::pair<uint32_t, int>> refs;
      CollectLeafRefs(tree.bvh, tree.bvh.root, 0, &refs);
      EXPECT_EQ(refs.size(), tree.leaves.size()) << width;
      for (const auto& [ref, depth] : refs) {
        const auto it = by_block.find(LeafFirstBlock(ref));
        ASSERT_NE(it, by_block.end());
        EXPECT_EQ(it->second.count, LeafTriangleCount(ref));
      }
    }
  }
}

TEST(WideCollapse, TheStepsTogetherAreCollapseBvh) {
  const MeshSoA soup = RandomSoup(5000, 42);
  const MeshSoA* list[] = {&soup};
  const std::vector<uint32_t> offsets = MeshTriangleOffsets(list);
  for (const BinnedSahConfig& config : {BinnedSahConfig{}, BigLeaves()}) {
    const BinaryScene binary = BuildBinary(list, config);
    for (int width : kWideWidths) {
      const WideBvh whole = CollapseBvh(binary.bvh, binary.tris, CollapseOptions{width});
      CollapsedTree tree = CollapseNodes(binary.bvh, CollapseOptions{width}, BoundsFrom(binary.tris));
      WideBvh& steps = tree.bvh;
      MeasureWideBvh(binary.bvh, &steps);
      steps.blocks = PackLeafBlocks(tree.leaves, tree.block_count, LeafSource(binary.tris));
      const TreeVector<TriBlock> from_meshes =
          PackLeafBlocks(tree.leaves, tree.block_count, LeafSource(list, offsets, binary.bvh.prim_indices));
      ASSERT_EQ(steps.node_storage.size(), whole.node_storage.size());
      EXPECT_EQ(std::memcmp(steps.node_storage.data(), whole.node_storage.data(),
                            whole.node_storage.size() * sizeof(NodeLine)),
                0);
      ASSERT_EQ(steps.blocks.size(), whole.blocks.size());
      EXPECT_EQ(std::memcmp(steps.blocks.data(), whole.blocks.data(), whole.blocks.size() * sizeof(TriBlock)), 0);
      ASSERT_EQ(from_meshes.size(), whole.blocks.size());
      EXPECT_EQ(std::memcmp(from_meshes.data(), whole.blocks.data(), whole.blocks.size() * sizeof(TriBlock)), 0);
      EXPECT_EQ(steps.root, whole.root);
      EXPECT_EQ(steps.leaf_count, whole.leaf_count);
      EXPECT_EQ(steps.leaf_triangles, whole.leaf_triangles);
      EXPECT_EQ(steps.max_depth, whole.max_depth);
      EXPECT_EQ(steps.sah_cost, whole.sah_cost);
    }
  }
}

// The figures against a plain recursive count, and the SAH cost against the same sum in
// another order (equal up to rounding).
TEST(WideCollapse, MeasureCountsWhatTheNodesHold) {
  const MeshSoA soup = RandomSoup(5000, 43);
  const MeshSoA* list[] = {&soup};
  for (const BinnedSahConfig& config : {BinnedSahConfig{}, BigLeaves()}) {
    const BinaryScene binary = BuildBinary(list, config);
    for (int width : kWideWidths) {
      const WideBvh wide = CollapseBvh(binary.bvh, binary.tris, CollapseOptions{width});
      std::vector<std::pair<uint32_t, int>> refs;
      CollectLeafRefs(wide, wide.root, 0, &refs);
      uint64_t triangles = 0;
      int deepest = 0;
      for (const auto& [ref, depth] : refs) {
        triangles += LeafTriangleCount(ref);
        deepest = std::max(deepest, depth);
      }
      EXPECT_EQ(wide.leaf_count, refs.size());
      EXPECT_EQ(wide.leaf_triangles, triangles);
      EXPECT_EQ(wide.leaf_triangles, soup.TriangleCount());
      EXPECT_EQ(wide.max_depth, deepest);
      // Node by node in array order: each node's area from its parent's slot.
      const auto slot_box = [&](const unsigned char* node, int k, float lo[3], float hi[3]) {
        for (int a = 0; a < 3; ++a) {
          std::memcpy(&lo[a], node + 4 * (size_t(a) * width + k), 4);
          std::memcpy(&hi[a], node + 4 * (size_t(3 + a) * width + k), 4);
        }
      };
      double cost = binary.bvh.nodes[0].HalfArea();
      for (size_t i = 0; i < wide.node_count; ++i) {
        const unsigned char* node = reinterpret_cast<const unsigned char*>(wide.node_storage.data()) + i * wide.NodeBytes();
        uint32_t child[16];
        std::memcpy(child, node + 24 * width, 4 * width);
        for (int k = 0; k < width; ++k) {
          if (child[k] == kEmptyChild) continue;
          float lo[3], hi[3];
          slot_box(node, k, lo, hi);
          cost += HalfArea(lo, hi) * (IsLeafRef(child[k]) ? LeafTriangleCount(child[k]) : 1u);
        }
      }
      const double expected = cost / binary.bvh.nodes[0].HalfArea();
      EXPECT_NEAR(wide.sah_cost, expected, 1e-12 * expected) << width;
    }
  }
}

TEST(WideCollapse, LeafRangeBoundsLeaveOutNonFiniteTriangles) {
  LeafTriangles tris;
  tris.Resize(3);
  const float corners[3][9] = {{0, 0, 0, 1, 0, 0, 0, 1, 0},
                               {std::numeric_limits<float>::quiet_NaN(), 0, 0, 9, 9, 9, -9, -9, -9},
                               {2, 2, 2, 3, 1, 2, 2, 3, -1}};
  for (uint32_t j = 0; j < 3; ++j) {
    const float* c = corners[j];
    tris.v0x[j] = c[0], tris.v0y[j] = c[1], tris.v0z[j] = c[2];
    tris.v1x[j] = c[3], tris.v1y[j] = c[4], tris.v1z[j] = c[5];
    tris.v2x[j] = c[6], tris.v2y[j] = c[7], tris.v2z[j] = c[8];
    tris.prim[j] = j;
  }
  float lo[3], hi[3];
  LeafRangeBounds(LeafSource(tris), 0, 3, lo, hi);
  EXPECT_EQ(lo[0], 0.0f);
  EXPECT_EQ(lo[2], -1.0f);
  EXPECT_EQ(hi[0], 3.0f);
  EXPECT_EQ(hi[1], 3.0f);
  LeafRangeBounds(LeafSource(tris), 1, 1, lo, hi);
  EXPECT_EQ(lo[0], std::numeric_limits<float>::infinity());
  EXPECT_EQ(hi[0], -std::numeric_limits<float>::infinity());
}

}  // namespace
}  // namespace lanes
