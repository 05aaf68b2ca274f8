// Reordering a batch before tracing (TraceOptions::reorder): the sort is a permutation grouped
// by direction octant, and the hits it returns, in the caller's order, are those of the
// unsorted batch for every kernel and BVH width.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "accel/accel.h"
#include "accel/ray_order.h"
#include "core/rng.h"
#include "core/warp.h"
#include "harness/blob_mesh.h"

namespace lanes {
namespace {

RayBatch RandomRays(size_t n, uint64_t seed) {
  Pcg32 rng(seed, 5);
  RayBatch rays;
  rays.Resize(n);
  for (size_t i = 0; i < n; ++i) {
    Ray r;
    r.origin = Vec3(rng.NextFloat() * 2 - 1, rng.NextFloat() * 2 - 1, rng.NextFloat() * 2 - 1) * 1.5f;
    r.direction = SquareToUniformSphere(Vec2(rng.NextFloat(), rng.NextFloat()));
    r.tnear = 0.0f;
    r.tfar = i % 7 == 0 ? 0.5f : INFINITY;
    rays.Set(i, r);
  }
  return rays;
}

int Octant(const RayBatch& rays, size_t i) {
  return (rays.dx[i] < 0 ? 1 : 0) | (rays.dy[i] < 0 ? 2 : 0) | (rays.dz[i] < 0 ? 4 : 0);
}

TEST(RayOrder, SortIsAPermutationGroupedByOctant) {
  const RayBatch rays = RandomRays(3000, 1);
  std::vector<uint32_t> order;
  SortRaysForCoherence(rays, &order);
  ASSERT_EQ(order.size(), rays.size());
  std::vector<uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);
  for (size_t j = 1; j < order.size(); ++j) ASSERT_LE(Octant(rays, order[j - 1]), Octant(rays, order[j])) << j;
  // Deterministic: the same rays give the same order.
  std::vector<uint32_t> again;
  SortRaysForCoherence(rays, &again);
  EXPECT_EQ(order, again);
}

TEST(RayOrder, ReorderedTracesReturnTheSameHitsInTheCallersOrder) {
  const MeshSoA mesh = GenerateBlobMesh(20000, 3);
  const MeshSoA* meshes[] = {&mesh};
  const RayBatch rays = RandomRays(4099, 2);
  for (int width : {4, 8, 16}) {
    AccelOptions options;
    options.bvh_width = width;
    const Accel accel = Accel::Build(meshes, options);
    for (TraceKernel kernel : {TraceKernel::kSingle, TraceKernel::kHybrid, TraceKernel::kPacket16}) {
      SCOPED_TRACE(std::string(TraceKernelName(kernel)) + " width " + std::to_string(width));
      TraceOptions plain, sorted;
      sorted.reorder = true;
      HitBatch a, b;
      accel.Intersect(rays, &a, kernel, plain);
      accel.Intersect(rays, &b, kernel, sorted);
      size_t hit = 0;
      for (size_t i = 0; i < rays.size(); ++i) {
        ASSERT_EQ(a.prim[i], b.prim[i]) << i;
        ASSERT_EQ(a.t[i], b.t[i]) << i;
        ASSERT_EQ(a.u[i], b.u[i]) << i;
        ASSERT_EQ(a.v[i], b.v[i]) << i;
        hit += a.prim[i] != kInvalidPrim;
      }
      EXPECT_GT(hit, rays.size() / 10);  // not a vacuous comparison of misses
      std::vector<uint8_t> oa, ob;
      accel.Occluded(rays, &oa, kernel, plain);
      accel.Occluded(rays, &ob, kernel, sorted);
      EXPECT_EQ(oa, ob);
    }
  }
}

}  // namespace
}  // namespace lanes
