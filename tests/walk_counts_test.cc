// The single-ray kernel's walk statistics (simd/walk_stats.h through CountClosest and
// CountAny): the reference's answers while counting, and counts that follow from the tree's
// shape, on every SIMD target.

#include <gtest/gtest.h>

#include <vector>

#include "accel/accel.h"
#include "accel/bvh_traversal.h"
#include "accel/ray_spans.h"
#include "accel/wide_bvh.h"
#include "core/error.h"
#include "simd/traverse.h"
#include "tests/wide_test_scenes.h"

namespace lanes {
namespace {

using namespace wide_testing;

WideBvh BuildWide(std::span<const MeshSoA* const> meshes, int width) {
  const BinaryScene binary = BuildBinary(meshes);
  return CollapseBvh(binary.bvh, binary.tris, CollapseOptions{width});
}

/// Closest hits of `rays`, counted into `counts`.
HitBatch CountClosestHits(const WideBvh& wide, const RayBatch& rays, TraceCounts* counts) {
  HitBatch hits;
  hits.Resize(rays.size());
  CountClosest(wide.View(), SpansOf(rays),
               {hits.t.data(), hits.u.data(), hits.v.data(), hits.prim.data()}, counts);
  return hits;
}

/// Any-hit answers of `rays`, counted into `counts`.
std::vector<uint8_t> CountOccluded(const WideBvh& wide, const RayBatch& rays, TraceCounts* counts) {
  std::vector<uint8_t> occluded(rays.size());
  CountAny(wide.View(), SpansOf(rays), occluded.data(), counts);
  return occluded;
}

RayBatch OneRay(const Ray& ray) { return ToRayBatch(std::vector<Ray>{ray}); }

TEST(WalkCounts, AnswersAreTheReferences) {
  const MeshSoA soup = RandomSoup(3000, 5);
  const MeshSoA cube = ClosedCube(12);
  for (const MeshSoA* mesh : {&soup, &cube}) {
    const MeshSoA* list[] = {mesh};
    const BBox box = BoundsOf(list);
    std::vector<Ray> rays = WithInvalid(TowardsBox(box, 1500, 3));
    const std::vector<Ray> inside = FromInside(box, 500, 4);
    rays.insert(rays.end(), inside.begin(), inside.end());
    const Reference ref = MakeReference(list, rays);
    size_t valid = 0;
    for (const Ray& r : rays) {
      PreparedRay p;
      valid += PrepareRay(r, &p);
    }
    EXPECT_LT(valid, rays.size());  // WithInvalid added some that must not count
    for (int width : kWideWidths) {
      const WideBvh wide = BuildWide(list, width);
      ForEachSimdTarget([&](const std::string& target) {
        TraceCounts counts;
        const HitBatch hits = CountClosestHits(wide, ref.rays, &counts);
        const std::vector<uint8_t> occluded = CountOccluded(wide, ref.rays, &counts);
        const Agreement a =
            ExpectSameAnswers(ref, hits, occluded, Label("counted " + target, width, TraceKernel::kSingle));
        EXPECT_GT(a.hits, rays.size() / 4);
        // Every valid ray was walked twice (closest, then any), and reached at least the root.
        EXPECT_EQ(counts.rays, 2 * valid);
        EXPECT_GE(counts.nodes, counts.rays);
        EXPECT_GE(counts.triangles, counts.leaves);
        EXPECT_LE(counts.triangles, kMaxLeafTriangles * counts.leaves);
      });
    }
  }
}

TEST(WalkCounts, CountsFollowTheTreesShape) {
  // One triangle: the root is a leaf, so a ray tests one leaf of one triangle and no node.
  MeshSoA one;
  Triangle(&one, Vertex(&one, {0, 0, 0}), Vertex(&one, {1, 0, 0}), Vertex(&one, {0, 1, 0}));
  const MeshSoA* single[] = {&one};
  const WideBvh leaf_root = BuildWide(single, 8);
  ASSERT_TRUE(IsLeafRef(leaf_root.root));
  ForEachSimdTarget([&](const std::string& target) {
    TraceCounts counts;
    const HitBatch hit =
        CountClosestHits(leaf_root, OneRay(Ray{{0.2f, 0.2f, 1.0f}, {0, 0, -1}, 0.0f, kInf}), &counts);
    EXPECT_EQ(hit.prim[0], 0u) << target;
    EXPECT_EQ(counts.rays, 1u) << target;
    EXPECT_EQ(counts.nodes, 0u) << target;
    EXPECT_EQ(counts.leaves, 1u) << target;
    EXPECT_EQ(counts.triangles, 1u) << target;
  });

  // A ray that passes beside every box tests the root's children and nothing else.
  const MeshSoA soup = RandomSoup(2000, 9);
  const MeshSoA* list[] = {&soup};
  const RayBatch beside = OneRay(Ray{{5, 5, 5}, {1, 0, 0}, 0.0f, kInf});
  for (int width : kWideWidths) {
    const WideBvh wide = BuildWide(list, width);
    ASSERT_FALSE(IsLeafRef(wide.root));
    ForEachSimdTarget([&](const std::string& target) {
      TraceCounts miss;
      EXPECT_EQ(CountClosestHits(wide, beside, &miss).prim[0], kInvalidPrim);
      EXPECT_EQ(CountOccluded(wide, beside, &miss)[0], 0);
      EXPECT_EQ(miss.rays, 2u);
      EXPECT_EQ(miss.nodes, 2u) << width << " " << target;
      EXPECT_EQ(miss.leaves, 0u) << width << " " << target;
    });
  }

  // An empty tree counts nothing.
  const WideBvh empty = CollapseBvh(Bvh2{}, LeafTriangles{}, CollapseOptions{16});
  TraceCounts none;
  EXPECT_EQ(CountClosestHits(empty, OneRay(Ray{{0, 0, 0}, {1, 0, 0}, 0.0f, kInf}), &none).prim[0],
            kInvalidPrim);
  EXPECT_EQ(none.rays, 0u);
  EXPECT_EQ(none.leaves, 0u);
}

TEST(WalkCounts, FacadeSumsTheWalksAndRefusesTheBinaryTree) {
  const MeshSoA soup = RandomSoup(2000, 11);
  const MeshSoA* list[] = {&soup};
  const std::vector<Ray> rays = TowardsBox(BoundsOf(list), 5000, 12);
  const RayBatch batch = ToRayBatch(rays);
  const Accel accel = Accel::Build(list, AccelOptions{8});
  const WideBvh wide = BuildWide(list, 8);
  for (bool any_hit : {false, true}) {
    TraceCounts expected;
    if (any_hit) CountOccluded(wide, batch, &expected);
    else CountClosestHits(wide, batch, &expected);
    const WalkCounts got = accel.CountWalks(batch, any_hit);
    EXPECT_EQ(got.rays, expected.rays);
    EXPECT_EQ(got.nodes, expected.nodes);
    EXPECT_EQ(got.leaves, expected.leaves);
    EXPECT_EQ(got.triangles, expected.triangles);
    EXPECT_GT(got.leaves, 0u);
  }
  const Accel binary = Accel::Build(list, AccelOptions{2});
  EXPECT_THROW(binary.CountWalks(batch, false), Error);
}

}  // namespace
}  // namespace lanes
