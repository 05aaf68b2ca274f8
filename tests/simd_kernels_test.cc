// Every traversal kernel (single, packet4/8/16, hybrid, auto) x BVH width (4, 8, 16) x SIMD
// target this machine runs, against the scalar brute-force reference: random soups, closed
// meshes and a grid hit at shared edges and vertices, coherent camera rays in one and in
// mixed octants, inactive lanes, invalid and non-finite rays, degenerate and extreme scenes.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "accel/ray_spans.h"
#include "accel/wide_bvh.h"
#include "simd/simd_targets.h"
#include "simd/traverse.h"
#include "tests/wide_test_scenes.h"

namespace lanes {
namespace {

using namespace wide_testing;

TEST(SimdKernelsTest, RandomSoup) {
  const MeshSoA soup = RandomSoup(3000, 1);
  const MeshSoA* list[] = {&soup};
  const BBox b = soup.Bounds();
  const Agreement a = ExpectAllKernelsMatch(
      list,
      {TowardsBox(b, 1500, 2), FromInside(b, 800, 3), AxisAligned(b, 400, 4),
       WithInvalid(TowardsBox(b, 300, 5)),
       // Coherent: one octant, then a view straight down -z whose rays change sign mid-image.
       Pinhole({2.5f, 1.7f, 3.0f}, {0.5f, 0.5f, 0.5f}, {0, 1, 0}, 0.35f, 40, 24),
       Pinhole({0.5f, 0.5f, 3.0f}, {0.5f, 0.5f, 0.5f}, {0, 1, 0}, 0.4f, 33, 21)},
      "soup");
  EXPECT_GT(a.hits, 1500u);
  EXPECT_EQ(a.occluded, a.hits);  // one interval, one answer: hit or not
}

TEST(SimdKernelsTest, SeveralMeshesUseGlobalPrimitiveIds) {
  const MeshSoA a = RandomSoup(400, 6), empty, b = RandomSoup(700, 7, 1.0f, Vec3(0.3f));
  const MeshSoA* list[] = {&a, &empty, &b};
  const BBox box = BoundsOf(list);
  const Agreement got =
      ExpectAllKernelsMatch(list, {TowardsBox(box, 800, 8), FromInside(box, 300, 9)}, "meshes");
  EXPECT_GT(got.hits, 300u);
}

// Rays through every vertex and through points on every edge, from inside (and back in from
// outside along the same line): on a closed mesh not one may escape.
std::vector<Ray> ThroughEdgesAndVertices(const MeshSoA& m, const std::vector<Vec3>& origins) {
  std::vector<Vec3> targets;
  for (size_t v = 0; v < m.VertexCount(); ++v) targets.push_back(m.Position(uint32_t(v)));
  Pcg32 rng(5, 7);
  for (size_t t = 0; t < m.TriangleCount(); ++t) {
    const uint32_t c[3] = {m.i0[t], m.i1[t], m.i2[t]};
    for (int e = 0; e < 3; ++e) {
      const Vec3 p = m.Position(c[e]), q = m.Position(c[(e + 1) % 3]);
      for (float s : {0.5f, 0.25f, rng.NextFloat()}) targets.push_back(p + (q - p) * s);
    }
  }
  std::vector<Ray> rays;
  for (const Vec3& o : origins) {
    for (const Vec3& p : targets) {
      rays.push_back({o, p - o});
      rays.push_back({o + (p - o) * 3.0f, o - p});
    }
  }
  return rays;
}

TEST(SimdKernelsTest, ClosedMeshesAreWatertight) {
  const MeshSoA cube = ClosedCube(6), sphere = ClosedSphere(10, 20);
  for (const MeshSoA* m : {&cube, &sphere}) {
    const MeshSoA* list[] = {m};
    const std::vector<Ray> rays = ThroughEdgesAndVertices(*m, {{0, 0, 0}, {0.2f, -0.35f, 0.1f}});
    const Agreement a = ExpectAllKernelsMatch(list, {rays}, m == &cube ? "cube" : "sphere");
    // The reference itself must be watertight, and every kernel matched it above.
    EXPECT_EQ(a.hits, rays.size());
    EXPECT_EQ(a.occluded, rays.size());
  }
}

TEST(SimdKernelsTest, GridSharedEdgesVerticesAndGrazingRays) {
  const int g = 16;
  const MeshSoA grid = FlatGrid(g);
  const MeshSoA* list[] = {&grid};
  Pcg32 rng(11, 3);
  std::vector<Ray> down;  // interior lattice points, edges and diagonals, from above
  for (int y = 1; y < g; ++y) {
    for (int x = 1; x < g; ++x) {
      const Vec3 p(float(x), float(y), 0.0f);
      for (const Vec3& target : {p, p + Vec3(0.5f, 0.0f, 0.0f), p + Vec3(0.0f, 0.25f, 0.0f),
                                 p + Vec3(0.375f, 0.375f, 0.0f)}) {
        const Vec3 from = target + Vec3(rng.NextFloat() - 0.5f, rng.NextFloat() - 0.5f, 2.0f);
        down.push_back({from, target - from});
        down.push_back({target + Vec3(0, 0, 1), {0, 0, -1}});  // straight down, axis-parallel
      }
    }
  }
  std::vector<Ray> grazing;  // in the plane of the grid, along and across lattice lines
  for (int k = 0; k <= g; ++k) {
    grazing.push_back({{-1.0f, float(k), 0.0f}, {1, 0, 0}});
    grazing.push_back({{float(k), -1.0f, 0.0f}, {0, 1, 0}});
    grazing.push_back({{-1.0f, float(k) + 0.5f, 0.0f}, {1, 0.01f, 0}});
    grazing.push_back({{float(k), float(k), 1e-7f}, {1, 1, 0}});
  }
  const Agreement a = ExpectAllKernelsMatch(list, {down, grazing}, "grid");
  EXPECT_GE(a.hits, down.size());  // every ray from above hits
}

TEST(SimdKernelsTest, InactiveLanesAndTails) {
  const MeshSoA soup = RandomSoup(1500, 12);
  const MeshSoA* list[] = {&soup};
  const std::vector<Ray> all = WithInvalid(TowardsBox(soup.Bounds(), 60, 13));
  std::vector<std::vector<Ray>> sets;
  for (size_t n : {1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 33, 47}) {
    sets.emplace_back(all.begin(), all.begin() + std::min(n, all.size()));
  }
  // Every ray invalid: packets with no active lane at all.
  std::vector<Ray> invalid;
  for (size_t i = 0; i < 37; ++i) invalid.push_back({{0.5f, 0.5f, -1.0f}, {0, 0, 1}, 2.0f, 1.0f});
  sets.push_back(invalid);
  ExpectAllKernelsMatch(list, sets, "tails");
}

TEST(SimdKernelsTest, NonFiniteAndUnboundedRays) {
  const MeshSoA soup = RandomSoup(800, 14);
  const MeshSoA* list[] = {&soup};
  std::vector<Ray> rays;
  const Vec3 c(0.5f);
  for (float bad : {kNaN, kInf, -kInf}) {
    for (int a = 0; a < 3; ++a) {
      Ray o{{-1.0f, 0.5f, 0.5f}, {1.0f, 0.01f, 0.02f}};
      o.origin[a] = bad;
      rays.push_back(o);
      Ray d{{-1.0f, 0.5f, 0.5f}, {1.0f, 0.01f, 0.02f}};
      d.direction[a] = bad;
      rays.push_back(d);
    }
    rays.push_back({{-1.0f, 0.5f, 0.5f}, {1, 0, 0}, bad, 10.0f});
    rays.push_back({{-1.0f, 0.5f, 0.5f}, {1, 0, 0}, 0.0f, bad});
  }
  // Valid: an unbounded interval both ways, a denormal direction, a huge one.
  rays.push_back({{-1.0f, 0.5f, 0.5f}, {1, 0, 0}, -kInf, kInf});
  rays.push_back({c, {1e-40f, 1e-40f, -1e-40f}});
  rays.push_back({{0.5f, 0.5f, -1.0f}, {0, 1e-30f, 3e38f}});
  const Reference ref = MakeReference(list, rays);
  for (size_t i = 0; i + 3 < rays.size(); ++i) EXPECT_EQ(ref.hits.prim[i], kInvalidPrim) << i;
  ExpectAllKernelsMatch(list, {rays}, "non-finite");
}

TEST(SimdKernelsTest, EmptyAndOneTriangleScenes) {
  const MeshSoA empty;
  MeshSoA one;
  Triangle(&one, Vertex(&one, {0, 0, 0}), Vertex(&one, {1, 0, 0}), Vertex(&one, {0, 1, 0}));
  const BBox around{Vec3(-1.0f), Vec3(1.0f)};
  const MeshSoA* none[] = {&empty};
  ExpectAllKernelsMatch(none, {FromInside(around, 40, 15)}, "empty");
  ExpectAllKernelsMatch(std::span<const MeshSoA* const>(), {FromInside(around, 20, 15)},
                        "no meshes");
  const MeshSoA* list[] = {&one};
  const Agreement a = ExpectAllKernelsMatch(
      list,
      {TowardsBox(around, 400, 16),
       std::vector<Ray>{{{0.25f, 0.25f, 1.0f}, {0, 0, -1}}, {{0.9f, 0.9f, 1.0f}, {0, 0, -1}}}},
      "one triangle");
  EXPECT_GT(a.hits, 10u);
}

TEST(SimdKernelsTest, IdenticalTrianglesHitTheLowestId) {
  MeshSoA m;
  for (int i = 0; i < 600; ++i) {
    Triangle(&m, Vertex(&m, {0, 0, 0}), Vertex(&m, {1, 0, 0}), Vertex(&m, {0, 1, 0}));
  }
  const MeshSoA* list[] = {&m};
  BBox around = m.Bounds();
  around.Extend(Vec3(0.3f, 0.3f, 1.0f));
  around.Extend(Vec3(0.3f, 0.3f, -1.0f));
  std::vector<Ray> rays = TowardsBox(around, 300, 17);
  rays.push_back({{0.2f, 0.3f, 1.0f}, {0, 0, -1}});
  const Reference ref = MakeReference(list, rays);
  EXPECT_EQ(ref.hits.prim.back(), 0u);
  const Agreement a = ExpectAllKernelsMatch(list, {rays}, "identical");
  EXPECT_GT(a.hits, 20u);
}

TEST(SimdKernelsTest, HugeAndTinyCoordinates) {
  for (float scale : {1e30f, 1e15f, 1e-15f, 1e-30f}) {
    const MeshSoA m = RandomSoup(600, 18, scale, Vec3(-0.5f * scale));
    const MeshSoA* list[] = {&m};
    // Directions as long as the scene is wide, so distances stay near 1: with unit ones at
    // scale 1e-15 the reference's own t underflows (to -0 for triangles behind the origin).
    std::vector<Ray> inside = FromInside(m.Bounds(), 200, 20);
    for (Ray& r : inside) r.direction = r.direction * scale;
    const Agreement a = ExpectAllKernelsMatch(list, {TowardsBox(m.Bounds(), 500, 19), inside},
                                              "scale " + std::to_string(scale));
    // Edge functions overflow or underflow float at the extreme scales, where rays may only
    // agree with the reference; at the moderate ones they must hit.
    if (scale == 1e15f || scale == 1e-15f) {
      EXPECT_GT(a.hits, 150u);
    }
  }
}

TEST(SimdKernelsTest, NonFiniteVerticesAndDegenerateTriangles) {
  MeshSoA m = RandomSoup(500, 21);
  const uint32_t nan = Vertex(&m, {kNaN, 0.5f, 0.5f}), inf = Vertex(&m, {0.5f, kInf, 0.5f});
  for (uint32_t i = 0; i < 40; ++i) Triangle(&m, nan, i, i + 1);
  for (uint32_t i = 0; i < 40; ++i) Triangle(&m, inf, i + 3, i + 7);
  for (uint32_t i = 0; i < 40; ++i) {
    const uint32_t p = Vertex(&m, {0.5f, 0.5f, float(i) * 0.01f});
    Triangle(&m, p, p, Vertex(&m, {0.6f, 0.5f, 0.5f}));  // zero area
  }
  const MeshSoA* list[] = {&m};
  const BBox b = RandomSoup(500, 21).Bounds();
  const Agreement a =
      ExpectAllKernelsMatch(list, {TowardsBox(b, 800, 22), AxisAligned(b, 300, 23)}, "degenerate");
  EXPECT_GT(a.hits, 200u);
}

// What the renderer hands the automatic kernel: each pixel's 32 camera rays next to each
// other, from one eye point through jittered points of the pixel, promised as runs of 32
// (so traced as 32-ray packets), with a short last run and invalid rays inside runs.
TEST(SimdKernelsTest, AutoKernelOnRunsOfCameraRaysThroughOnePixel) {
  const MeshSoA soup = RandomSoup(2500, 31);
  const MeshSoA* list[] = {&soup};
  const Vec3 eye(2.0f, 2.0f, 2.5f), f = Normalize(Vec3(0.5f) - eye);
  const Vec3 r = Normalize(Cross(f, Vec3(0, 1, 0))), u = Cross(r, f);
  const int w = 13, h = 11;
  Pcg32 rng(32, 7);
  std::vector<Ray> rays;
  for (int p = 0; p < w * h; ++p)
    for (int s = 0; s < 32; ++s) {
      const float sx = (2.0f * (float(p % w) + rng.NextFloat()) / float(w) - 1.0f) * 0.4f;
      const float sy = (1.0f - 2.0f * (float(p / w) + rng.NextFloat()) / float(h)) * 0.4f;
      Ray ray{eye, f + r * sx + u * sy};
      if (s == 5) ray.tfar = -1.0f;  // invalid: tfar < tnear
      rays.push_back(ray);
    }
  rays.resize(rays.size() - 7);
  const Reference ref = MakeReference(list, rays);
  TraceOptions runs;
  runs.coherent_run = 32;
  for (int width : kWideWidths) {
    const Accel accel = Accel::Build(list, AccelOptions{width});
    ForEachSimdTarget([&](const std::string&) {
      HitBatch hits;
      std::vector<uint8_t> occluded;
      accel.Intersect(ref.rays, &hits, TraceKernel::kAuto, runs);
      accel.Occluded(ref.rays, &occluded, TraceKernel::kAuto, runs);
      const Agreement a = ExpectSameAnswers(ref, hits, occluded, "runs of 32, width " + std::to_string(width));
      EXPECT_GT(a.hits, 500u);  // the soup fills about a fifth of the view
    });
  }
}

TEST(SimdKernelsTest, HybridAtEverySwitchThreshold) {
  const MeshSoA soup = RandomSoup(2500, 24);
  const MeshSoA* list[] = {&soup};
  const BBox b = soup.Bounds();
  const std::vector<Reference> refs = {
      MakeReference(list, Pinhole({2.0f, 2.0f, 2.5f}, Vec3(0.5f), {0, 1, 0}, 0.4f, 37, 29)),
      MakeReference(list, WithInvalid(FromInside(b, 500, 25)))};
  for (int width : kWideWidths) {
    const Accel accel = Accel::Build(list, AccelOptions{width});
    ForEachSimdTarget([&](const std::string&) {
      for (int threshold : {0, 1, 3, 8, 16, 100}) {
        TraceOptions options;
        options.hybrid_switch_threshold = threshold;
        for (const Reference& ref : refs) {
          HitBatch hits;
          std::vector<uint8_t> occluded;
          accel.Intersect(ref.rays, &hits, TraceKernel::kHybrid, options);
          accel.Occluded(ref.rays, &occluded, TraceKernel::kHybrid, options);
          ExpectSameAnswers(
              ref, hits, occluded,
              "hybrid width " + std::to_string(width) + " threshold " + std::to_string(threshold));
          // And with 32-ray packets (the automatic kernel on batches promising runs of 32).
          TraceOptions promised = options;
          promised.coherent_run = kHybrid32Rays;
          accel.Intersect(ref.rays, &hits, TraceKernel::kAuto, promised);
          accel.Occluded(ref.rays, &occluded, TraceKernel::kAuto, promised);
          ExpectSameAnswers(
              ref, hits, occluded,
              "hybrid32 width " + std::to_string(width) + " threshold " + std::to_string(threshold));
        }
      }
    });
  }
}

// Leaves beyond one reference's 16 triangles (a builder told to make big leaves) go through
// the collapse's leaf splitting; the kernels must not notice.
TEST(SimdKernelsTest, BigLeavesThroughTheKernelApi) {
  const MeshSoA soup = RandomSoup(3000, 26);
  const MeshSoA* list[] = {&soup};
  BinnedSahConfig config;
  config.max_leaf_size = 100;
  config.traversal_cost = 60.0;  // leaves are cheap: the SAH keeps big ones
  const BinaryScene binary = BuildBinary(list, config);
  uint32_t biggest = 0;
  for (const Bvh2Node& n : binary.bvh.nodes) biggest = std::max(biggest, n.count);
  EXPECT_GT(biggest, kMaxLeafTriangles);
  const Reference ref = MakeReference(list, TowardsBox(soup.Bounds(), 700, 27));
  const SimdKernel kernels[] = {SimdKernel::kSingle,   SimdKernel::kPacket4, SimdKernel::kPacket8,
                                SimdKernel::kPacket16, SimdKernel::kHybrid,  SimdKernel::kHybrid32};
  for (int width : kWideWidths) {
    const WideBvh wide = CollapseBvh(binary.bvh, binary.tris, CollapseOptions{width});
    ForEachSimdTarget([&](const std::string&) {
      for (SimdKernel kernel : kernels) {
        HitBatch hits;
        hits.Resize(ref.rays.size());
        std::vector<uint8_t> occluded(ref.rays.size());
        const RaySpans spans = SpansOf(ref.rays);
        const int threshold = TraceOptions{}.hybrid_switch_threshold;
        TraceClosest(wide.View(), spans, kernel, threshold,
                     {hits.t.data(), hits.u.data(), hits.v.data(), hits.prim.data()});
        TraceAny(wide.View(), spans, kernel, threshold, occluded.data());
        ExpectSameAnswers(
            ref, hits, occluded,
            "big leaves width " + std::to_string(width) + " kernel " + std::to_string(int(kernel)));
      }
    });
  }
}

}  // namespace
}  // namespace lanes
