// Binned SAH builder: structural invariants on ordinary and pathological input, the SAH
// actually steering splits, and the same tree for any thread count.

#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "accel/binned_sah_builder.h"
#include "accel/bvh2.h"
#include "core/rng.h"

namespace lanes {
namespace {

struct Prims {
  std::vector<BBox> boxes;
  std::vector<Vec3> centroids;

  size_t size() const { return boxes.size(); }
  void AddTriangle(Vec3 a, Vec3 b, Vec3 c) {
    BBox box;
    box.Extend(a);
    box.Extend(b);
    box.Extend(c);
    boxes.push_back(box);
    centroids.push_back(a * (1.0f / 3.0f) + b * (1.0f / 3.0f) + c * (1.0f / 3.0f));
  }
};

Vec3 RandomPoint(Pcg32& rng) { return {rng.NextFloat(), rng.NextFloat(), rng.NextFloat()}; }

// n small triangles scattered in [offset, offset + scale]^3.
Prims RandomSoup(size_t n, uint64_t seed, float scale = 1.0f, Vec3 offset = Vec3(0.0f)) {
  Pcg32 rng(seed, 7);
  Prims p;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 c = RandomPoint(rng);
    const Vec3 a = c + (RandomPoint(rng) - Vec3(0.5f)) * 0.02f;
    const Vec3 b = c + (RandomPoint(rng) - Vec3(0.5f)) * 0.02f;
    const Vec3 d = c + (RandomPoint(rng) - Vec3(0.5f)) * 0.02f;
    p.AddTriangle(offset + a * scale, offset + b * scale, offset + d * scale);
  }
  return p;
}

// Checks everything a consumer of a Bvh2 relies on and returns the number of leaves.
// Reports through gtest; a failed check stops the walk early.
size_t CheckInvariants(const Bvh2& bvh, const Prims& prims, const BinnedSahConfig& config) {
  const size_t n = prims.size();
  EXPECT_EQ(bvh.prim_indices.size(), n);
  if (n == 0) {
    EXPECT_TRUE(bvh.nodes.empty());
    return 0;
  }
  EXPECT_FALSE(bvh.nodes.empty());
  if (bvh.nodes.empty()) return 0;

  // Every primitive exactly once.
  std::vector<int> seen(n, 0);
  for (uint32_t p : bvh.prim_indices) {
    EXPECT_LT(p, n);
    if (p < n) ++seen[p];
  }
  for (size_t i = 0; i < n; ++i) {
    EXPECT_EQ(seen[i], 1) << "primitive " << i;
    if (seen[i] != 1) return 0;
  }

  // More primitives than max_leaf_size * 2^max_depth can only fit in bigger leaves.
  uint64_t leaf_cap = config.max_leaf_size;
  if (config.max_depth < 40 && n > (leaf_cap << config.max_depth)) {
    leaf_cap = (n + (uint64_t{1} << config.max_depth) - 1) >> config.max_depth;
  }

  // Depth-first walk: left child = next node, leaves cover [0, n) in order, child boxes
  // inside their parent, node boxes tight.
  std::vector<int> visits(bvh.nodes.size(), 0);
  std::vector<int> depth_of(bvh.nodes.size(), 0);
  std::vector<uint32_t> stack = {0};
  uint32_t next_leaf_begin = 0;
  size_t leaves = 0;
  int max_depth = 0;
  while (!stack.empty()) {
    const uint32_t i = stack.back();
    stack.pop_back();
    EXPECT_LT(i, bvh.nodes.size());
    if (i >= bvh.nodes.size()) return 0;
    ++visits[i];
    const Bvh2Node& node = bvh.nodes[i];
    const BBox box = node.Bounds();
    max_depth = std::max(max_depth, depth_of[i]);
    if (node.IsLeaf()) {
      ++leaves;
      EXPECT_EQ(node.offset, next_leaf_begin) << "leaves out of depth-first order";
      EXPECT_LE(node.count, leaf_cap);
      next_leaf_begin = node.offset + node.count;
      EXPECT_LE(next_leaf_begin, n);
      if (next_leaf_begin > n) return 0;
      BBox expect;
      for (uint32_t j = node.offset; j < next_leaf_begin; ++j) {
        expect.Extend(prims.boxes[bvh.prim_indices[j]]);
      }
      if (!expect.Empty()) {
        EXPECT_EQ(box.min, expect.min) << "leaf " << i;
        EXPECT_EQ(box.max, expect.max) << "leaf " << i;
      }
      continue;
    }
    const uint32_t left = i + 1, right = node.offset;
    EXPECT_GT(right, left) << "node " << i;
    EXPECT_LT(right, bvh.nodes.size());
    if (right <= left || right >= bvh.nodes.size()) return 0;
    BBox children;
    for (uint32_t c : {left, right}) {
      const BBox cb = bvh.nodes[c].Bounds();
      children.Extend(cb);
      if (!cb.Empty()) {
        EXPECT_GE(cb.min.x, box.min.x);
        EXPECT_GE(cb.min.y, box.min.y);
        EXPECT_GE(cb.min.z, box.min.z);
        EXPECT_LE(cb.max.x, box.max.x);
        EXPECT_LE(cb.max.y, box.max.y);
        EXPECT_LE(cb.max.z, box.max.z);
      }
      depth_of[c] = depth_of[i] + 1;
    }
    if (!children.Empty()) {
      EXPECT_EQ(box.min, children.min) << "node " << i << " not tight";
      EXPECT_EQ(box.max, children.max) << "node " << i << " not tight";
    }
    stack.push_back(right);  // left on top: depth-first, left subtree first
    stack.push_back(left);
  }
  EXPECT_EQ(next_leaf_begin, n) << "leaves do not cover every primitive";
  for (size_t i = 0; i < visits.size(); ++i) {
    EXPECT_EQ(visits[i], 1) << "node " << i << " reached " << visits[i] << " times";
    if (visits[i] != 1) break;
  }
  EXPECT_EQ(bvh.max_depth, max_depth);
  EXPECT_LE(bvh.max_depth, config.max_depth);
  EXPECT_EQ(bvh.nodes.size(), 2 * leaves - 1);
  return leaves;
}

// Small thresholds so a test-sized input takes the parallel binning and task paths.
BinnedSahConfig ParallelConfig() {
  BinnedSahConfig config;
  config.parallel_binning_threshold = 300;
  config.task_threshold = 40;
  return config;
}

Bvh2 BuildIn(int threads, const Prims& p, const BinnedSahConfig& config) {
  tbb::task_arena arena(threads);
  Bvh2 bvh;
  arena.execute([&] { bvh = BuildBinnedSah(p.boxes, p.centroids, config); });
  return bvh;
}

TEST(BuilderTest, EmptyInputGivesEmptyTree) {
  Prims p;
  const Bvh2 bvh = BuildBinnedSah(p.boxes, p.centroids);
  EXPECT_TRUE(bvh.nodes.empty());
  EXPECT_TRUE(bvh.prim_indices.empty());
  EXPECT_EQ(bvh.max_depth, 0);
}

TEST(BuilderTest, SinglePrimitiveIsOneLeaf) {
  Prims p;
  p.AddTriangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  const Bvh2 bvh = BuildBinnedSah(p.boxes, p.centroids);
  ASSERT_EQ(bvh.nodes.size(), 1u);
  EXPECT_TRUE(bvh.nodes[0].IsLeaf());
  EXPECT_EQ(bvh.nodes[0].count, 1u);
  EXPECT_EQ(bvh.nodes[0].Bounds().max, Vec3(1, 1, 0));
  CheckInvariants(bvh, p, {});
}

TEST(BuilderTest, RandomSoupInvariants) {
  const Prims p = RandomSoup(20000, 1);
  const BinnedSahConfig config;
  const Bvh2 bvh = BuildBinnedSah(p.boxes, p.centroids, config);
  const size_t leaves = CheckInvariants(bvh, p, config);
  EXPECT_GT(leaves, 20000u / config.max_leaf_size);
  EXPECT_LT(bvh.max_depth, 40);
}

TEST(BuilderTest, ParallelPathsInvariants) {
  const Prims p = RandomSoup(30000, 2);
  const BinnedSahConfig config = ParallelConfig();
  CheckInvariants(BuildIn(2, p, config), p, config);
}

TEST(BuilderTest, MaxLeafSizeIsRespected) {
  // Big triangles overlap so much that SAH prefers fat leaves; the cap must still hold.
  Pcg32 rng(3, 3);
  Prims p;
  for (int i = 0; i < 5000; ++i) {
    p.AddTriangle(RandomPoint(rng), RandomPoint(rng), RandomPoint(rng));
  }
  for (uint32_t max_leaf : {1u, 2u, 4u, 8u}) {
    BinnedSahConfig config;
    config.max_leaf_size = max_leaf;
    const Bvh2 bvh = BuildBinnedSah(p.boxes, p.centroids, config);
    CheckInvariants(bvh, p, config);
  }
}

TEST(BuilderTest, SahSeparatesClusters) {
  // Two far-apart clusters: any sane SAH splits them at the root.
  Prims a = RandomSoup(500, 4, 1.0f, Vec3(0.0f));
  const Prims b = RandomSoup(700, 5, 1.0f, Vec3(100.0f, 0.0f, 0.0f));
  a.boxes.insert(a.boxes.end(), b.boxes.begin(), b.boxes.end());
  a.centroids.insert(a.centroids.end(), b.centroids.begin(), b.centroids.end());
  const Bvh2 bvh = BuildBinnedSah(a.boxes, a.centroids);
  CheckInvariants(bvh, a, {});
  ASSERT_FALSE(bvh.nodes[0].IsLeaf());
  const BBox left = bvh.nodes[1].Bounds(), right = bvh.nodes[bvh.nodes[0].offset].Bounds();
  EXPECT_TRUE(left.max.x < 50.0f || right.max.x < 50.0f);
  EXPECT_TRUE(left.min.x > 50.0f || right.min.x > 50.0f);
}

TEST(BuilderTest, SahMakesLeafWhenSplittingDoesNotPay) {
  // Four copies of one big triangle: any split costs 1 + 4 > 4, so one leaf.
  Prims p;
  for (int i = 0; i < 4; ++i) p.AddTriangle({0, 0, 0}, {1, 0, 0}, {0, 1, 1});
  // Slightly different centroids so binning can split if it (wrongly) wanted to.
  for (int i = 0; i < 4; ++i) p.centroids[i].x += 0.01f * float(i);
  const Bvh2 bvh = BuildBinnedSah(p.boxes, p.centroids);
  ASSERT_EQ(bvh.nodes.size(), 1u);
  EXPECT_EQ(bvh.nodes[0].count, 4u);

  // Two tiny far-apart triangles: splitting is much cheaper than one leaf.
  Prims q;
  q.AddTriangle({0, 0, 0}, {0.01f, 0, 0}, {0, 0.01f, 0});
  q.AddTriangle({10, 10, 10}, {10.01f, 10, 10}, {10, 10.01f, 10});
  const Bvh2 split = BuildBinnedSah(q.boxes, q.centroids);
  EXPECT_EQ(split.nodes.size(), 3u);
}

TEST(BuilderTest, SameTreeForAnyThreadCount) {
  const Prims p = RandomSoup(50000, 6);
  for (const BinnedSahConfig& config : {BinnedSahConfig{}, ParallelConfig()}) {
    const Bvh2 one = BuildIn(1, p, config);
    // More threads than the machine has would only be clamped (with a TBB warning).
    for (int threads : {2, std::max(2, tbb::this_task_arena::max_concurrency())}) {
      const Bvh2 many = BuildIn(threads, p, config);
      ASSERT_EQ(one.nodes.size(), many.nodes.size()) << threads << " threads";
      EXPECT_EQ(
          std::memcmp(one.nodes.data(), many.nodes.data(), one.nodes.size() * sizeof(Bvh2Node)), 0)
          << threads << " threads";
      EXPECT_TRUE(
          std::equal(one.prim_indices.begin(), one.prim_indices.end(), many.prim_indices.begin()))
          << threads << " threads";
      EXPECT_EQ(one.max_depth, many.max_depth);
    }
  }
}

TEST(BuilderTest, IdenticalPrimitives) {
  Prims p;
  for (int i = 0; i < 10000; ++i) p.AddTriangle({1, 2, 3}, {2, 2, 3}, {1, 3, 3});
  for (const BinnedSahConfig& config : {BinnedSahConfig{}, ParallelConfig()}) {
    const Bvh2 bvh = BuildIn(2, p, config);
    CheckInvariants(bvh, p, config);
    // All centroids coincide, so only median splits are possible: a balanced tree.
    EXPECT_LE(bvh.max_depth, 12);
  }
}

TEST(BuilderTest, PrimitivesOnALineAndAPoint) {
  Prims line, point;
  for (int i = 0; i < 5000; ++i) {
    const float x = float(i) * 0.001f;
    line.AddTriangle({x, 0, 0}, {x + 0.0005f, 0, 0}, {x + 0.0002f, 0, 0});  // zero area
    point.AddTriangle({1, 1, 1}, {1, 1, 1}, {1, 1, 1});
  }
  for (const Prims* p : {&line, &point}) {
    const BinnedSahConfig config = ParallelConfig();
    CheckInvariants(BuildIn(2, *p, config), *p, config);
  }
}

TEST(BuilderTest, PrimitivesInAPlane) {
  Pcg32 rng(8, 8);
  Prims p;
  for (int i = 0; i < 10000; ++i) {
    const Vec3 c(rng.NextFloat(), rng.NextFloat(), 0.0f);
    p.AddTriangle(c, c + Vec3(0.01f, 0, 0), c + Vec3(0, 0.01f, 0));
  }
  const BinnedSahConfig config;
  CheckInvariants(BuildBinnedSah(p.boxes, p.centroids, config), p, config);
}

TEST(BuilderTest, DepthBoundHoldsOnAdversarialInput) {
  // Exponentially spaced primitives: SAH peels off one at a time, which would make the tree
  // as deep as the primitive count without the depth guard.
  Prims p;
  for (int i = 0; i < 250; ++i) {
    const float x = std::ldexp(1.0f, i / 2 - 60) * (i % 2 ? 1.5f : 1.0f);
    p.AddTriangle({x, 0, 0}, {x * 1.01f, 1e-30f, 0}, {x, 0, 1e-30f});
  }
  const BinnedSahConfig config;
  const Bvh2 bvh = BuildBinnedSah(p.boxes, p.centroids, config);
  CheckInvariants(bvh, p, config);

  // A tight bound forces halving early enough that leaves still fit max_leaf_size (250
  // primitives need 5 levels of 8-leaves); below that the depth bound wins over leaf size.
  for (int max_depth : {0, 1, 3, 5, 8, 12}) {
    BinnedSahConfig tight;
    tight.max_depth = max_depth;
    const Bvh2 adversarial = BuildBinnedSah(p.boxes, p.centroids, tight);
    CheckInvariants(adversarial, p, tight);
    const Prims soup = RandomSoup(2000, 9);
    CheckInvariants(BuildBinnedSah(soup.boxes, soup.centroids, tight), soup, tight);
  }
}

TEST(BuilderTest, HugeTinyAndMixedCoordinates) {
  for (float scale : {1e30f, 1e38f, 1e-30f, 1e-40f /* denormal */}) {
    const Prims p = RandomSoup(3000, 10, scale);
    const BinnedSahConfig config = ParallelConfig();
    CheckInvariants(BuildIn(2, p, config), p, config);
  }
  // Both ends of the float range in one scene (centroid extents overflow to inf).
  Prims mixed = RandomSoup(1000, 11, 3e38f, Vec3(-1.5e38f));
  const Prims tiny = RandomSoup(1000, 12, 1e-30f);
  mixed.boxes.insert(mixed.boxes.end(), tiny.boxes.begin(), tiny.boxes.end());
  mixed.centroids.insert(mixed.centroids.end(), tiny.centroids.begin(), tiny.centroids.end());
  CheckInvariants(BuildBinnedSah(mixed.boxes, mixed.centroids), mixed, {});
}

TEST(BuilderTest, EmptyBoxesStillLandInALeaf) {
  // What the facade passes for triangles with non-finite corners.
  Prims p = RandomSoup(1000, 13);
  for (size_t i = 0; i < p.size(); i += 7) {
    p.boxes[i] = BBox();
    p.centroids[i] = Vec3(0.0f);
  }
  const BinnedSahConfig config;
  CheckInvariants(BuildBinnedSah(p.boxes, p.centroids, config), p, config);
  Prims all_empty;
  all_empty.boxes.assign(100, BBox());
  all_empty.centroids.assign(100, Vec3(0.0f));
  CheckInvariants(BuildBinnedSah(all_empty.boxes, all_empty.centroids, config), all_empty, config);
}

TEST(BuilderTest, BinCountsWork) {
  const Prims p = RandomSoup(5000, 14);
  for (int bins : {2, 8, 32, BinnedSahConfig::kMaxBins}) {
    BinnedSahConfig config;
    config.bin_count = bins;
    CheckInvariants(BuildBinnedSah(p.boxes, p.centroids, config), p, config);
  }
}

}  // namespace
}  // namespace lanes
