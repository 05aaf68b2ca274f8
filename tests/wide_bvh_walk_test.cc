// The counting walk of a wide BVH (accel/wide_bvh_walk.h): the reference's answers, and
// counts that follow from the tree's shape.

#include "accel/wide_bvh_walk.h"

#include <gtest/gtest.h>

#include <vector>

#include "accel/accel.h"
#include "core/error.h"
#include "tests/wide_test_scenes.h"

namespace lanes {
namespace {

using namespace wide_testing;

WideBvh BuildWide(std::span<const MeshSoA* const> meshes, int width) {
  const BinaryScene binary = BuildBinary(meshes);
  return CollapseBvh(binary.bvh, binary.tris, CollapseOptions{width});
}

TEST(WideBvhWalk, AnswersAreTheReferences) {
  const MeshSoA soup = RandomSoup(3000, 5);
  const MeshSoA cube = ClosedCube(12);
  for (const MeshSoA* mesh : {&soup, &cube}) {
    const MeshSoA* list[] = {mesh};
    const BBox box = BoundsOf(list);
    std::vector<Ray> rays = WithInvalid(TowardsBox(box, 1500, 3));
    const std::vector<Ray> inside = FromInside(box, 500, 4);
    rays.insert(rays.end(), inside.begin(), inside.end());
    const Reference ref = MakeReference(list, rays);
    for (int width : kWideWidths) {
      const WideBvh wide = BuildWide(list, width);
      HitBatch hits;
      hits.Resize(rays.size());
      std::vector<uint8_t> occluded(rays.size());
      WalkCounts counts;
      for (size_t i = 0; i < rays.size(); ++i) {
        const TriangleHit h = WalkClosest(wide, rays[i], &counts);
        hits.t[i] = h.t;
        hits.u[i] = h.u;
        hits.v[i] = h.v;
        hits.prim[i] = h.prim;
        occluded[i] = WalkAny(wide, rays[i], &counts) ? 1 : 0;
      }
      const Agreement a = ExpectSameAnswers(ref, hits, occluded, Label("walk", width, TraceKernel::kSingle));
      EXPECT_GT(a.hits, rays.size() / 4);
      // Every valid ray was walked twice (closest, then any), and reached at least the root.
      size_t valid = 0;
      for (const Ray& r : rays) {
        PreparedRay p;
        valid += PrepareRay(r, &p);
      }
      EXPECT_LT(valid, rays.size());  // WithInvalid added some that must not count
      EXPECT_EQ(counts.rays, 2 * valid);
      EXPECT_GE(counts.nodes, counts.rays);
      EXPECT_GE(counts.triangles, counts.leaves);
      EXPECT_LE(counts.triangles, kMaxLeafTriangles * counts.leaves);
    }
  }
}

TEST(WideBvhWalk, CountsFollowTheTreesShape) {
  // One triangle: the root is a leaf, so a ray tests one leaf of one triangle and no node.
  MeshSoA one;
  Triangle(&one, Vertex(&one, {0, 0, 0}), Vertex(&one, {1, 0, 0}), Vertex(&one, {0, 1, 0}));
  const MeshSoA* single[] = {&one};
  const WideBvh leaf_root = BuildWide(single, 8);
  ASSERT_TRUE(IsLeafRef(leaf_root.root));
  WalkCounts counts;
  const TriangleHit hit = WalkClosest(leaf_root, Ray{{0.2f, 0.2f, 1.0f}, {0, 0, -1}, 0.0f, kInf}, &counts);
  EXPECT_EQ(hit.prim, 0u);
  EXPECT_EQ(counts.rays, 1u);
  EXPECT_EQ(counts.nodes, 0u);
  EXPECT_EQ(counts.leaves, 1u);
  EXPECT_EQ(counts.triangles, 1u);

  // A ray that passes beside every box tests the root's children and nothing else.
  const MeshSoA soup = RandomSoup(2000, 9);
  const MeshSoA* list[] = {&soup};
  for (int width : kWideWidths) {
    const WideBvh wide = BuildWide(list, width);
    ASSERT_FALSE(IsLeafRef(wide.root));
    WalkCounts miss;
    EXPECT_FALSE(WalkClosest(wide, Ray{{5, 5, 5}, {1, 0, 0}, 0.0f, kInf}, &miss).Hit());
    EXPECT_FALSE(WalkAny(wide, Ray{{5, 5, 5}, {1, 0, 0}, 0.0f, kInf}, &miss));
    EXPECT_EQ(miss.rays, 2u);
    EXPECT_EQ(miss.nodes, 2u) << width;
    EXPECT_EQ(miss.leaves, 0u) << width;
  }

  // An empty tree counts nothing.
  const WideBvh empty = CollapseBvh(Bvh2{}, LeafTriangles{}, CollapseOptions{16});
  WalkCounts none;
  EXPECT_FALSE(WalkClosest(empty, Ray{{0, 0, 0}, {1, 0, 0}, 0.0f, kInf}, &none).Hit());
  EXPECT_EQ(none.rays, 0u);
  EXPECT_EQ(none.leaves, 0u);
}

TEST(WideBvhWalk, FacadeSumsTheWalksAndRefusesTheBinaryTree) {
  const MeshSoA soup = RandomSoup(2000, 11);
  const MeshSoA* list[] = {&soup};
  const std::vector<Ray> rays = TowardsBox(BoundsOf(list), 5000, 12);
  const RayBatch batch = ToRayBatch(rays);
  const Accel accel = Accel::Build(list, AccelOptions{8});
  const WideBvh wide = BuildWide(list, 8);
  for (bool any_hit : {false, true}) {
    WalkCounts expected;
    for (const Ray& r : rays) {
      if (any_hit) WalkAny(wide, r, &expected);
      else WalkClosest(wide, r, &expected);
    }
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
