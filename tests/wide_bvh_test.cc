// The collapse of the binary tree into wide nodes: structure, leaf blocks, bounds, stats,
// and the facade's wide builds.

#include "accel/wide_bvh.h"

#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <set>
#include <vector>

#include "accel/accel.h"
#include "simd/wide_bvh_layout.h"
#include "tests/wide_test_scenes.h"

namespace lanes {
namespace {

using namespace wide_testing;

// Each of node's octant lists holds every slot once, the unused ones first, then the used
// ones by box centre along the octant's diagonal, farthest first.
template <int N>
void CheckOctantOrders(const WideNode<N>& node, uint32_t child_count) {
  for (int p = 0; p < 4; ++p) {
    std::set<int> seen;
    double previous = std::numeric_limits<double>::infinity();
    for (int i = 0; i < N; ++i) {
      const int slot = node.order[p][i];
      ASSERT_LT(slot, N);
      EXPECT_TRUE(seen.insert(slot).second) << "slot " << slot << " twice in list " << p;
      EXPECT_EQ(uint32_t(slot) < child_count, uint32_t(i) >= N - child_count)
          << "list " << p << " position " << i;
      if (uint32_t(slot) >= child_count) continue;
      double along = 0.0;
      for (int a = 0; a < 3; ++a) {
        const double sign = a < 2 && (p >> a & 1) ? -1.0 : 1.0;
        along += sign * (double(node.bounds[a][slot]) + double(node.bounds[3 + a][slot]));
      }
      if (!std::isfinite(along)) continue;
      // The builder sums in float: allow its rounding.
      EXPECT_LE(along, previous + 1e-5 * (std::fabs(along) + 1.0)) << "list " << p << " position " << i;
      previous = along;
    }
  }
}

template <int N>
struct Walk {
  const WideBvh& wide;
  std::vector<uint32_t> prims;  // every leaf lane's primitive, in visiting order
  std::vector<uint32_t> leaf_sizes;
  size_t nodes_seen = 0;
  int deepest = 0;

  uint32_t Prim(uint32_t ref, uint32_t k) const { return LeafPrim(wide.blocks.data(), ref, k); }

  // Visits `ref`, which its parent bounds by [lo, hi]; checks what it can on the way.
  void Visit(uint32_t ref, const float lo[3], const float hi[3], int depth) {
    if (IsLeafRef(ref)) {
      deepest = std::max(deepest, depth);
      const uint32_t first = LeafFirstBlock(ref), count = LeafTriangleCount(ref);
      ASSERT_GE(first, 1u) << "block 0 is the never-hit block";
      // Every leaf's rows, read a whole 16-lane vector at a time, stay inside the array.
      ASSERT_LE(first + LeafBlocks(ref) + kSpareTriBlocks, wide.blocks.size());
      ASSERT_LE(LeafRow(wide.blocks.data(), ref, 8) + kMaxLeafTriangles,
                wide.blocks.back().data + 10 * kTriBlockSize);
      ASSERT_EQ(LeafLanes(ref) % kTriBlockSize, 0u);
      leaf_sizes.push_back(count);
      for (uint32_t k = 0; k < LeafLanes(ref); ++k) {
        const uint32_t prim = Prim(ref, k);
        if (k >= count) {  // padding
          EXPECT_EQ(prim, kPaddingPrim);
          EXPECT_TRUE(std::isnan(LeafRow(wide.blocks.data(), ref, 0)[k]));
          continue;
        }
        prims.push_back(prim);
        float p[9];
        bool finite = true;
        for (int row = 0; row < 9; ++row) {
          p[row] = LeafRow(wide.blocks.data(), ref, row)[k];
          finite = finite && std::isfinite(p[row]);
        }
        if (!finite) continue;
        for (int row = 0; row < 9; ++row) {
          EXPECT_GE(p[row], lo[row % 3]);
          EXPECT_LE(p[row], hi[row % 3]);
        }
      }
      return;
    }
    ASSERT_LT(ref, wide.node_count);
    ++nodes_seen;
    const WideNode<N>& node = wide.Nodes<N>()[ref];
    const uint32_t child_count = uint32_t(ChildCount(node));
    ASSERT_GE(child_count, 1u);
    CheckOctantOrders(node, child_count);
    for (uint32_t k = 0; k < uint32_t(N); ++k) {
      float clo[3], chi[3];
      for (int a = 0; a < 3; ++a) {
        clo[a] = node.bounds[a][k];
        chi[a] = node.bounds[3 + a][k];
      }
      if (k >= child_count) {
        EXPECT_EQ(node.child[k], kEmptyChild);
        for (int a = 0; a < 3; ++a) {
          EXPECT_EQ(clo[a], kInf);
          EXPECT_EQ(chi[a], -kInf);
        }
        continue;
      }
      // A child's box lies within its parent's (empty boxes of never-hit triangles aside).
      if (clo[0] <= chi[0]) {
        for (int a = 0; a < 3; ++a) {
          EXPECT_GE(clo[a], lo[a]);
          EXPECT_LE(chi[a], hi[a]);
        }
      }
      Visit(node.child[k], clo, chi, depth + 1);
    }
  }
};

template <int N>
Walk<N> WalkTree(const WideBvh& wide) {
  Walk<N> walk{wide, {}, {}, 0, 0};
  const float lo[3] = {-kInf, -kInf, -kInf}, hi[3] = {kInf, kInf, kInf};
  if (wide.root != kEmptyChild) walk.Visit(wide.root, lo, hi, 0);
  return walk;
}

template <int N>
void CheckCollapse(const MeshSoA& mesh, const CollapseOptions& options) {
  const MeshSoA* list[] = {&mesh};
  const BinaryScene binary = BuildBinary(list);
  const WideBvh wide = CollapseBvh(binary.bvh, binary.tris, options);
  EXPECT_EQ(wide.width, N);
  const Walk<N> walk = WalkTree<N>(wide);
  // Every triangle in exactly one leaf lane.
  std::vector<uint32_t> prims = walk.prims;
  std::sort(prims.begin(), prims.end());
  ASSERT_EQ(prims.size(), mesh.TriangleCount());
  for (size_t i = 0; i < prims.size(); ++i) ASSERT_EQ(prims[i], i);
  EXPECT_EQ(walk.nodes_seen, wide.node_count);  // no unreachable nodes
  EXPECT_EQ(walk.leaf_sizes.size(), wide.leaf_count);
  EXPECT_EQ(wide.leaf_triangles, mesh.TriangleCount());
  EXPECT_EQ(walk.deepest, wide.max_depth);
  EXPECT_LE(wide.max_depth, binary.bvh.max_depth);
  for (uint32_t s : walk.leaf_sizes) {
    EXPECT_LE(s, std::max<uint32_t>(8, options.merge_leaf_triangles));
  }
  // The never-hit block that empty slots refer to.
  for (uint32_t j = 0; j < uint32_t(kTriBlockSize); ++j) {
    EXPECT_EQ(walk.Prim(kEmptyChild, j), kPaddingPrim);
    EXPECT_TRUE(std::isnan(LeafRow(wide.blocks.data(), kEmptyChild, 5)[j]));
  }
  EXPECT_EQ(wide.View().nodes, static_cast<const void*>(wide.node_storage.data()));
  EXPECT_EQ(reinterpret_cast<uintptr_t>(wide.node_storage.data()) % 64, 0u);
}

TEST(WideBvhTest, CollapseKeepsEveryTriangleOnceInsideItsBoxes) {
  const MeshSoA soup = RandomSoup(5000, 31);
  CheckCollapse<4>(soup, CollapseOptions{4});
  CheckCollapse<8>(soup, CollapseOptions{8});
  CheckCollapse<16>(soup, CollapseOptions{16});
  CheckCollapse<8>(soup, CollapseOptions{8, 1});   // no merging: binary leaves as they are
  CheckCollapse<8>(soup, CollapseOptions{8, 16});  // merging up to four blocks
  const MeshSoA sphere = ClosedSphere(30, 60);
  CheckCollapse<4>(sphere, CollapseOptions{4});
  CheckCollapse<16>(sphere, CollapseOptions{16});
}

// Reading triangles from the meshes gives the same nodes and blocks as packing them first.
TEST(WideBvhTest, CollapseFromMeshesMatchesCollapseFromPackedTriangles) {
  const MeshSoA soup = RandomSoup(4000, 35);
  const MeshSoA empty;
  const MeshSoA sphere = ClosedSphere(20, 40);
  const MeshSoA* list[] = {&soup, &empty, &sphere};
  const std::vector<uint32_t> offsets = MeshTriangleOffsets(list);
  const BinaryScene binary = BuildBinary(list);
  for (int width : kWideWidths) {
    const WideBvh packed = CollapseBvh(binary.bvh, binary.tris, CollapseOptions{width});
    const WideBvh direct = CollapseBvh(binary.bvh, list, offsets, CollapseOptions{width});
    ASSERT_EQ(packed.node_storage.size(), direct.node_storage.size()) << width;
    ASSERT_EQ(packed.blocks.size(), direct.blocks.size()) << width;
    EXPECT_EQ(std::memcmp(packed.node_storage.data(), direct.node_storage.data(),
                          packed.node_storage.size() * sizeof(NodeLine)),
              0)
        << width;
    EXPECT_EQ(std::memcmp(packed.blocks.data(), direct.blocks.data(),
                          packed.blocks.size() * sizeof(TriBlock)),
              0)
        << width;
    EXPECT_EQ(packed.root, direct.root);
    EXPECT_EQ(packed.sah_cost, direct.sah_cost);
  }
}

// A binary tree whose subtrees of up to merge_leaf_triangles were never built collapses to
// the same wide nodes as the full tree: only the order of triangles inside a leaf may differ.
TEST(WideBvhTest, LeafThresholdGivesTheSameWideTree) {
  const MeshSoA soup = RandomSoup(20000, 36);
  const MeshSoA* list[] = {&soup};
  const BinaryScene full = BuildBinary(list);
  BinnedSahConfig config;
  config.leaf_threshold = kMaxLeafTriangles;
  const BinaryScene cut = BuildBinary(list, config);
  EXPECT_LT(cut.bvh.nodes.size(), full.bvh.nodes.size() / 4);
  for (int width : kWideWidths) {
    const WideBvh a = CollapseBvh(full.bvh, full.tris, CollapseOptions{width});
    const WideBvh b = CollapseBvh(cut.bvh, cut.tris, CollapseOptions{width});
    ASSERT_EQ(a.node_storage.size(), b.node_storage.size()) << width;
    EXPECT_EQ(std::memcmp(a.node_storage.data(), b.node_storage.data(),
                          a.node_storage.size() * sizeof(NodeLine)),
              0)
        << width;
    EXPECT_EQ(a.root, b.root);
    EXPECT_EQ(a.sah_cost, b.sah_cost);
    EXPECT_EQ(a.max_depth, b.max_depth);
    ASSERT_EQ(a.blocks.size(), b.blocks.size());
    // Same triangles in every leaf, leaves met in the same order. A node is read through
    // the layout's byte offsets (child refs after the 6 N bounds), which holds for every
    // width.
    const auto leaf_sets = [&](const WideBvh& w) {
      std::vector<std::vector<uint32_t>> sets;
      const auto visit = [&](auto&& self, uint32_t ref) -> void {
        if (IsLeafRef(ref)) {
          std::vector<uint32_t> ids(LeafTriangleCount(ref));
          for (uint32_t k = 0; k < ids.size(); ++k) ids[k] = LeafPrim(w.blocks.data(), ref, k);
          std::sort(ids.begin(), ids.end());
          sets.push_back(ids);
          return;
        }
        // From the storage's first byte, not through one line's array (UBSan flags that).
        const unsigned char* node =
            reinterpret_cast<const unsigned char*>(w.node_storage.data()) + size_t(ref) * w.NodeBytes();
        uint32_t child[16];
        std::memcpy(child, node + 24 * w.width, 4 * w.width);
        for (int k = 0; k < w.width && child[k] != kEmptyChild; ++k) self(self, child[k]);
      };
      if (w.root != kEmptyChild) visit(visit, w.root);
      return sets;
    };
    EXPECT_EQ(leaf_sets(a), leaf_sets(b)) << width;
  }
}

TEST(WideBvhTest, EveryNodeIsAChildOnce) {
  const MeshSoA soup = RandomSoup(20000, 32);
  const MeshSoA* list[] = {&soup};
  const BinaryScene binary = BuildBinary(list);
  double previous_sah = 1e30;
  for (int width : kWideWidths) {
    const WideBvh wide = CollapseBvh(binary.bvh, binary.tris, CollapseOptions{width});
    size_t children = 0;
    for (size_t i = 0; i < wide.node_count; ++i) {
      const uint32_t count = uint32_t(width == 4   ? ChildCount(wide.Nodes<4>()[i])
                                      : width == 8 ? ChildCount(wide.Nodes<8>()[i])
                                                   : ChildCount(wide.Nodes<16>()[i]));
      EXPECT_GE(count, 2u) << width << " " << i;
      EXPECT_LE(count, uint32_t(width)) << width << " " << i;
      children += count;
    }
    EXPECT_EQ(children, wide.node_count + wide.leaf_count - 1) << width;  // a tree
    // Wider nodes mean fewer levels and, with a wide node costing one step, a lower SAH.
    EXPECT_GT(wide.sah_cost, 1.0);
    EXPECT_LT(wide.sah_cost, previous_sah) << width;
    previous_sah = wide.sah_cost;
  }
}

// The collapse's cut (which binary nodes are opened into the wide node above them) is the
// cheapest there is: on a tree small enough to try every cut, none has a lower SAH cost.
TEST(WideBvhTest, CutIsTheCheapest) {
  const MeshSoA soup = RandomSoup(34, 8);
  const MeshSoA* list[] = {&soup};
  const BinaryScene binary = BuildBinary(list);
  const auto& nodes = binary.bvh.nodes;
  constexpr uint32_t kMerge = 2;
  // Triangles under each node (children follow their parent, so a backward pass sees them).
  std::vector<uint32_t> under(nodes.size());
  for (size_t i = nodes.size(); i-- > 0;)
    under[i] = nodes[i].IsLeaf() ? nodes[i].count : under[i + 1] + under[nodes[i].offset];
  const auto leaf_like = [&](uint32_t b) { return nodes[b].IsLeaf() || under[b] <= kMerge; };
  const auto area = [&](uint32_t b) { return nodes[b].HalfArea(); };
  // The binary nodes a cut may open (the root is always a wide node), and the fixed leaves.
  std::vector<uint32_t> openable;
  double leaf_cost = 0;
  std::vector<uint32_t> todo = {0};
  while (!todo.empty()) {
    const uint32_t b = todo.back();
    todo.pop_back();
    if (leaf_like(b)) {
      leaf_cost += area(b) * under[b];
      continue;
    }
    if (b != 0) openable.push_back(b);
    todo.push_back(b + 1);
    todo.push_back(nodes[b].offset);
  }
  ASSERT_GE(openable.size(), 10u);
  ASSERT_LE(openable.size(), 20u);
  for (int width : kWideWidths) {
    const WideBvh wide = CollapseBvh(binary.bvh, binary.tris, CollapseOptions{width, kMerge});
    std::vector<uint8_t> opened(nodes.size());
    // Children of the wide node made from b under the cut `opened`.
    std::function<int(uint32_t)> frontier = [&](uint32_t c) {
      return opened[c] ? frontier(c + 1) + frontier(nodes[c].offset) : 1;
    };
    double best = std::numeric_limits<double>::infinity();
    for (uint32_t mask = 0; mask < (1u << openable.size()); ++mask) {
      for (size_t k = 0; k < openable.size(); ++k) opened[openable[k]] = (mask >> k) & 1;
      bool fits = true;
      double cost = 0;
      for (uint32_t b : openable)
        if (!opened[b]) fits = fits && frontier(b + 1) + frontier(nodes[b].offset) <= width, cost += area(b);
      fits = fits && frontier(1) + frontier(nodes[0].offset) <= width;
      if (fits) best = std::min(best, cost + area(0));
    }
    const double cheapest_sah = (best + leaf_cost) / area(0);
    EXPECT_NEAR(wide.sah_cost, cheapest_sah, 1e-9 * cheapest_sah) << width;
  }
}

// The cut searched as parallel tasks is the serial search's, byte for byte.
TEST(WideBvhTest, ParallelCutIsTheSerialCut) {
  const MeshSoA soup = RandomSoup(20000, 36);
  const MeshSoA* list[] = {&soup};
  const BinaryScene binary = BuildBinary(list);
  for (int width : kWideWidths) {
    CollapseOptions serial{width}, parallel{width};
    serial.parallel_cut_triangles = UINT32_MAX;
    parallel.parallel_cut_triangles = 64;
    const WideBvh a = CollapseBvh(binary.bvh, binary.tris, serial);
    const WideBvh b = CollapseBvh(binary.bvh, binary.tris, parallel);
    ASSERT_EQ(a.node_storage.size(), b.node_storage.size()) << width;
    EXPECT_EQ(std::memcmp(a.node_storage.data(), b.node_storage.data(), a.node_storage.size() * sizeof(NodeLine)), 0)
        << width;
    EXPECT_EQ(a.sah_cost, b.sah_cost) << width;
  }
}

TEST(WideBvhTest, TinyAndEmptyTrees) {
  MeshSoA one;
  Triangle(&one, Vertex(&one, {0, 0, 0}), Vertex(&one, {1, 0, 0}), Vertex(&one, {0, 1, 0}));
  const MeshSoA* list[] = {&one};
  const BinaryScene binary = BuildBinary(list);
  for (int width : kWideWidths) {
    const WideBvh wide = CollapseBvh(binary.bvh, binary.tris, CollapseOptions{width});
    EXPECT_TRUE(IsLeafRef(wide.root));
    EXPECT_EQ(LeafTriangleCount(wide.root), 1u);
    EXPECT_EQ(wide.node_count, 0u);
    EXPECT_EQ(wide.leaf_count, 1u);
    const WideBvh empty = CollapseBvh(Bvh2{}, LeafTriangles{}, CollapseOptions{width});
    EXPECT_EQ(empty.root, kEmptyChild);
    EXPECT_EQ(empty.node_count, 0u);
    EXPECT_EQ(empty.blocks.size(), 1u + kSpareTriBlocks);
  }
}

TEST(WideBvhTest, LayoutSizes) {
  static_assert(alignof(WideNode<4>) == 64 && alignof(WideNode<16>) == 64);
  EXPECT_EQ(sizeof(WideNode<4>), 128u);
  EXPECT_EQ(sizeof(WideNode<8>), 256u);
  EXPECT_EQ(sizeof(WideNode<16>), 512u);
  EXPECT_EQ(sizeof(TriBlock), 160u);
  EXPECT_EQ(LeafFirstBlock(MakeLeafRef(kMaxLeafBlock, 16)), kMaxLeafBlock);
  EXPECT_EQ(LeafTriangleCount(MakeLeafRef(kMaxLeafBlock, 16)), 16u);
  EXPECT_EQ(LeafTriangleCount(MakeLeafRef(7, 1)), 1u);
  EXPECT_TRUE(IsLeafRef(kEmptyChild));
  EXPECT_FALSE(IsLeafRef(kMaxLeafBlock));
}

TEST(WideBvhTest, FacadeStatsForEachWidth) {
  const MeshSoA soup = RandomSoup(6000, 33);
  const MeshSoA* list[] = {&soup};
  const Accel binary = Accel::Build(list, AccelOptions{2});
  EXPECT_EQ(binary.stats().bvh_width, 2);
  for (int width : kWideWidths) {
    const Accel accel = Accel::Build(list, AccelOptions{width});
    const BvhStats& s = accel.stats();
    EXPECT_EQ(s.bvh_width, width);
    EXPECT_EQ(s.triangles, 6000u);
    EXPECT_EQ(s.bytes_per_node, uint64_t(32 * width));
    EXPECT_GT(s.leaf_nodes, s.interior_nodes);
    EXPECT_GT(s.avg_tris_per_leaf, 2.0);  // small binary leaves merged
    EXPECT_LE(s.avg_tris_per_leaf, double(kMaxLeafTriangles));
    // Nodes, plus at least one 160-byte block per leaf and the never-hit block.
    EXPECT_GE(s.bvh_bytes, s.interior_nodes * s.bytes_per_node + (s.leaf_nodes + 1) * 160);
    // Merged leaves cost more triangle tests than the binary tree's (what the SAH counts),
    // and save node visits (what it underrates): no order between the two is implied.
    EXPECT_GT(s.sah_cost, 1.0);
    EXPECT_LT(s.sah_cost, 6000.0);
    EXPECT_LT(s.max_depth, binary.stats().max_depth);
    EXPECT_GT(s.build_ms, 0.0);
  }
}

TEST(WideBvhTest, SameTreeForAnyThreadCount) {
  // Big enough that the collapse's cut search splits into parallel tasks too.
  const MeshSoA soup = RandomSoup(80000, 34);
  const MeshSoA* list[] = {&soup};
  BvhStats stats[2];
  for (int threads : {1, 2}) {
    tbb::task_arena arena(threads);
    arena.execute([&] { stats[threads - 1] = Accel::Build(list, AccelOptions{8}).stats(); });
  }
  EXPECT_EQ(stats[0].interior_nodes, stats[1].interior_nodes);
  EXPECT_EQ(stats[0].leaf_nodes, stats[1].leaf_nodes);
  EXPECT_EQ(stats[0].sah_cost, stats[1].sah_cost);
  EXPECT_EQ(stats[0].max_depth, stats[1].max_depth);
}

}  // namespace
}  // namespace lanes
