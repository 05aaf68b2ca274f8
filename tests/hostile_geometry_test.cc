// Geometry and rays chosen to break a BVH: identical, coplanar and collinear triangles,
// coordinates at the ends of the float range, mixed scales, 16 million tiny triangles, rays
// with zero, NaN or infinite components, and input that drives the builder to its depth bound.
// Each must build, terminate, and give brute force's answers through every kernel, BVH width
// and SIMD target.

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <vector>

#include "accel/accel.h"
#include "accel/binned_sah_builder.h"
#include "accel/bvh2.h"
#include "core/error.h"
#include "geometry/obj_loader.h"
#include "tests/simd_target_param.h"
#include "tests/wide_test_scenes.h"

namespace lanes {
namespace {

using namespace wide_testing;

// The binary tree's scalar traversal as well as the wide kernels.
constexpr int kEveryWidth[] = {2, 4, 8, 16};

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

/// The cases that trace through the SIMD kernels, once per target.
using HostileGeometryPerTarget = testing::SimdTargetTest;

/// Rays that must hit: from outside `b` at its centre and at random points in it, plus
/// rays from inside and with zero direction components.
std::vector<std::vector<Ray>> ProbeSets(const BBox& b, uint64_t seed) {
  return {TowardsBox(b, 400, seed), FromInside(b, 200, seed + 1), AxisAligned(b, 200, seed + 2),
          WithInvalid(TowardsBox(b, 120, seed + 3))};
}

TEST_P(HostileGeometryPerTarget, AllTrianglesIdentical) {
  MeshSoA m;
  const uint32_t a = Vertex(&m, {0, 0, 0}), b = Vertex(&m, {1, 0, 0}), c = Vertex(&m, {0, 1, 0.5f});
  for (int i = 0; i < 3000; ++i) Triangle(&m, a, b, c);
  // The same triangle again with its own (bit-identical) vertices.
  for (int i = 0; i < 1000; ++i)
    Triangle(&m, Vertex(&m, {0, 0, 0}), Vertex(&m, {1, 0, 0}), Vertex(&m, {0, 1, 0.5f}));
  const MeshSoA* list[] = {&m};
  // Rays aimed at points inside the triangle, from both sides: each must hit (all 4000 tie;
  // brute force names the lowest index, the kernels must match it up to a tie).
  std::vector<std::vector<Ray>> sets = ProbeSets(BBox{Vec3(-0.5f), Vec3(1.5f)}, 100);
  std::vector<Ray> aimed;
  Pcg32 rng(101, 5);
  for (int i = 0; i < 300; ++i) {
    const float u = 0.9f * rng.NextFloat(), v = (0.9f - u) * rng.NextFloat();
    const Vec3 p(u, v, 0.5f * v);
    aimed.push_back({p + Vec3(0.1f, -0.2f, 2.0f), Vec3(-0.1f, 0.2f, -2.0f)});
    aimed.push_back({p - Vec3(0.3f, 0.1f, 1.0f), Vec3(0.3f, 0.1f, 1.0f) * 0.5f});
  }
  sets.push_back(aimed);
  const Agreement got = ExpectAllKernelsMatch(list, sets, "identical", kEveryWidth);
  EXPECT_GE(got.hits, aimed.size());
  const Accel accel = Accel::Build(list, AccelOptions{16});
  EXPECT_LE(accel.stats().max_depth, kBvhMaxDepth);
  EXPECT_EQ(accel.stats().triangles, 4000u);
}

/// Closest hits must hit or miss as the binary tree does, any-hit answers must be equal, and
/// where the triangle differs it must be hit at the same distance up to float error (|o| ~ 1,
/// unit directions): overlapping coplanar triangles are z-fighting, every one of them is "the"
/// closest, and which one a traversal meets first depends on rounding in the triangle test.
/// Every answer must be one the double-precision reference accepts.
void ExpectSameUpToCoplanarTies(std::span<const MeshSoA* const> meshes, const std::vector<Ray>& rays,
                                const std::string& what) {
  const Reference ref = MakeReference(meshes, rays);
  std::vector<Accel> accels;
  for (int width : kEveryWidth) accels.push_back(Accel::Build(meshes, AccelOptions{width}));
  ForEachSimdTarget([&](const std::string&) {
    for (size_t w = 0; w < accels.size(); ++w) {
      for (TraceKernel kernel : kAllKernels) {
        HitBatch hits;
        std::vector<uint8_t> occluded;
        accels[w].Intersect(ref.rays, &hits, kernel);
        accels[w].Occluded(ref.rays, &occluded, kernel);
        int failures = 0;
        for (size_t i = 0; i < rays.size() && failures < 3; ++i) {
          const bool want_hit = ref.float_hits.prim[i] != kInvalidPrim;
          const bool ok =
              (hits.prim[i] != kInvalidPrim) == want_hit && occluded[i] == ref.float_occluded[i] &&
              (!want_hit || std::fabs(hits.t[i] - ref.float_hits.t[i]) <= 1e-6f * (1.0f + ref.float_hits.t[i])) &&
              ref.verdicts[i].AcceptsClosest({hits.t[i], hits.u[i], hits.v[i], hits.prim[i]}) &&
              ref.verdicts[i].AcceptsOccluded(occluded[i] != 0);
          if (!ok) {
            ++failures;
            ADD_FAILURE() << Label(what, kEveryWidth[w], kernel) << " ray " << i << ": prim " << hits.prim[i]
                          << " t " << hits.t[i] << ", binary tree prim " << ref.float_hits.prim[i]
                          << " t " << ref.float_hits.t[i] << ", reference prim " << ref.hits.prim[i]
                          << " t " << ref.hits.t[i];
          }
        }
      }
    }
  });
}

TEST_P(HostileGeometryPerTarget, EveryVertexOnOnePlane) {
  // A 24 x 24 tiling (no overlaps: answers must match brute force exactly) laid into the
  // planes z = 0.25, y = 0.25, x = 0.25 and the tilted plane through (0, 0, 1) spanned by
  // (1, 0, -1) and (0, 1, -1).
  const MeshSoA grid = FlatGrid(24);
  for (int plane = 0; plane < 4; ++plane) {
    MeshSoA m = grid;
    for (size_t v = 0; v < m.VertexCount(); ++v) {
      const float a = m.px[v] / 24.0f, b = m.py[v] / 24.0f;
      Vec3 p;
      if (plane == 0) p = {a, b, 0.25f};
      else if (plane == 1) p = {a, 0.25f, b};
      else if (plane == 2) p = {0.25f, a, b};
      else p = {a, b, 1.0f - a - b};
      m.px[v] = p.x, m.py[v] = p.y, m.pz[v] = p.z;
    }
    const MeshSoA* list[] = {&m};
    const BBox b = m.Bounds();
    const BBox around{b.min - Vec3(0.1f), b.max + Vec3(0.1f)};
    const Agreement got = ExpectAllKernelsMatch(list, ProbeSets(around, 210 + uint64_t(plane)),
                                                "plane " + std::to_string(plane), kEveryWidth);
    EXPECT_GT(got.hits, 200u) << plane;
  }
  // Overlapping coplanar triangles (random triangles flattened into x = 0.25), seen from
  // everywhere, including from just off the plane.
  MeshSoA soup = RandomSoup(3000, 220, 1.0f, Vec3(0.0f), 0.2f);
  for (float& x : soup.px) x = 0.25f;
  const MeshSoA* list[] = {&soup};
  std::vector<Ray> rays = TowardsBox(BBox{Vec3(0.15f), Vec3(1.1f)}, 600, 221);
  const std::vector<Ray> inside = FromInside(BBox{Vec3(0.0f), Vec3(1.1f)}, 600, 222);
  rays.insert(rays.end(), inside.begin(), inside.end());
  ExpectSameUpToCoplanarTies(list, rays, "overlapping coplanar");
}

TEST_P(HostileGeometryPerTarget, EveryVertexOnOneLine) {
  // Zero-area triangles only: nothing to hit, nothing to loop on.
  Pcg32 rng(300, 1);
  MeshSoA line;
  for (int i = 0; i < 2000; ++i) {
    uint32_t v[3];
    for (uint32_t& k : v) {
      const float s = rng.NextFloat();
      k = Vertex(&line, {s, 2 * s, -s});
    }
    Triangle(&line, v[0], v[1], v[2]);
  }
  const MeshSoA* only[] = {&line};
  const BBox b{Vec3(-1.0f), Vec3(2.0f)};
  ExpectAllKernelsMatch(only, ProbeSets(b, 310), "line", kEveryWidth);
  // With one real triangle among them, that one is still found.
  MeshSoA with_one = line;
  Triangle(&with_one, Vertex(&with_one, {0, 0, 0}), Vertex(&with_one, {1, 0, 0}), Vertex(&with_one, {0, 1, 0}));
  const MeshSoA* list[] = {&with_one};
  std::vector<Ray> down;
  for (int i = 0; i < 64; ++i) down.push_back({{0.1f + 0.01f * float(i), 0.2f, 1.0f}, {0, 0, -1}});
  const Agreement got = ExpectAllKernelsMatch(list, {down}, "line plus one", kEveryWidth);
  EXPECT_EQ(got.hits, down.size());
  // The OBJ loader drops them all and says why.
  EXPECT_THROW(LoadObjText("v 0 0 0\nv 1 1 1\nv 2 2 2\nv 3 3 3\nf 1 2 3\nf 2 3 4\n", "line.obj"), Error);
}

/// `n` rays along +-z onto random points of the square [-scale/2, scale/2]^2, from z = -+0.75
/// scale, with unit or tiny directions.
std::vector<Ray> AlongZ(float scale, int n, uint64_t seed) {
  std::vector<Ray> rays;
  Pcg32 rng(seed, 2);
  for (int i = 0; i < n; ++i) {
    const Vec3 at = Vec3(rng.NextFloat() - 0.5f, rng.NextFloat() - 0.5f, 0.0f) * scale;
    rays.push_back({{at.x, at.y, -0.75f * scale}, {0, 0, i % 2 ? 1.0f : 1e-3f}});
    rays.push_back({{at.x, at.y, 0.75f * scale}, {1e-3f, -1e-3f, -1.0f}});
  }
  return rays;
}

TEST_P(HostileGeometryPerTarget, CoordinatesNearTheFloatLimits) {
  // Up to the loader's bound (kMaxWorldCoordinate) hits must be found.
  {
    const float scale = kMaxWorldCoordinate;
    const MeshSoA m = RandomSoup(2000, 400, scale, Vec3(-0.5f * scale), 0.3f);
    const MeshSoA* list[] = {&m};
    const Agreement got = ExpectAllKernelsMatch(list, {AlongZ(scale, 300, 401), FromInside(m.Bounds(), 200, 402)},
                                                "1e12", kEveryWidth);
    EXPECT_GT(got.hits, 150u);
  }
  // Past it, up to +-3e38 (box extents and SAH areas overflow to infinity), the float
  // triangle test overflows and loses hits -- the loader refuses such meshes for that reason
  // -- but nothing may crash or loop, and every kernel must still agree with brute force.
  for (float scale : {1e20f, 1e38f, 3e38f}) {
    const MeshSoA m = RandomSoup(2000, 403, scale, Vec3(-0.5f * scale), 0.3f);
    const MeshSoA* list[] = {&m};
    ExpectAllKernelsMatch(list, {AlongZ(scale, 200, 404), FromInside(m.Bounds(), 100, 405)},
                          "limits " + std::to_string(scale), kEveryWidth);
  }
  EXPECT_THROW(LoadObjText("v 0 0 0\nv 3e38 0 0\nv 0 -3e38 0\nf 1 2 3\n", "far.obj"), Error);
}

TEST_P(HostileGeometryPerTarget, MixedTinyAndHugeScales) {
  // Twelve orders of magnitude apart in one scene: 1e-6-sized triangles at the origin and
  // 1e6-sized ones around it. Every hit must be found.
  for (float small : {1e-6f, 1e-20f}) {
    const float big = 1.0f / small;
    const MeshSoA tiny = RandomSoup(1500, 500, small, Vec3(-0.5f * small), 0.2f);
    const MeshSoA huge = RandomSoup(1500, 501, big, Vec3(-0.5f * big), 0.2f);
    const MeshSoA* list[] = {&tiny, &huge};
    std::vector<Ray> at_tiny;
    Pcg32 rng(502, 3);
    for (int i = 0; i < 400; ++i) {
      const Vec3 target = Vec3(rng.NextFloat() - 0.5f, rng.NextFloat() - 0.5f, 0.0f) * (0.4f * small);
      at_tiny.push_back({{target.x, target.y, -10 * small}, {0, 0, 1}, 0.0f, 20 * small});
      at_tiny.push_back({target + Vec3(0, 0, 10 * small), {1e-3f * float(i % 7), 0, -1}});
    }
    const Agreement got = ExpectAllKernelsMatch(
        list, {at_tiny, AlongZ(big, 200, 503), FromInside(tiny.Bounds(), 200, 504)},
        "mixed " + std::to_string(small), kEveryWidth);
    // With 1e20 (past the loader's bound) the huge triangles' hits are lost to overflow, as
    // above; at 1e-6 / 1e6 nothing may be.
    if (small == 1e-6f) {
      EXPECT_GT(got.hits, 600u);
    }
  }
}

TEST_P(HostileGeometryPerTarget, RaysWithZeroNaNAndInfComponents) {
  const MeshSoA cube = ClosedCube(6);
  const MeshSoA* list[] = {&cube};
  std::vector<Ray> rays;
  const float specials[] = {0.0f, -0.0f, kNaN, kInf, -kInf, 1e-45f, -1e-45f, 3e38f};
  // Every special value in every component of origin, direction, tnear and tfar.
  for (float s : specials) {
    for (int c = 0; c < 8; ++c) {
      Ray r{{0.3f, -0.2f, -3.0f}, {0.01f, 0.02f, 1.0f}};
      if (c < 3) r.origin[c] = s;
      else if (c < 6) r.direction[c - 3] = s;
      else if (c == 6) r.tnear = s;
      else r.tfar = s;
      rays.push_back(r);
    }
  }
  // All-zero and all-NaN rays, from inside and outside.
  rays.push_back({{0, 0, 0}, {0, 0, 0}});
  rays.push_back({{0, 0, -3}, {0, 0, 0}});
  rays.push_back({{kNaN, kNaN, kNaN}, {kNaN, kNaN, kNaN}, kNaN, kNaN});
  rays.push_back({{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}, -kInf, kInf});
  const Reference ref = MakeReference(list, rays);
  // What must happen: a NaN or infinite origin or direction, or a NaN interval end, or a zero
  // direction, misses; a zero component or a denormal one is an ordinary ray.
  for (size_t i = 0; i < rays.size(); ++i) {
    const Ray& r = rays[i];
    const bool broken = !IsFinite(r.origin) || !IsFinite(r.direction) || std::isnan(r.tnear) ||
                        std::isnan(r.tfar) || (r.direction.x == 0 && r.direction.y == 0 && r.direction.z == 0);
    if (broken) {
      EXPECT_EQ(ref.hits.prim[i], kInvalidPrim) << "ray " << i;
    }
  }
  const Agreement got = ExpectAllKernelsMatch(list, {rays}, "special rays", kEveryWidth);
  EXPECT_GT(got.hits, 20u);
}

TEST_P(HostileGeometryPerTarget, DenormalDirectionComponents) {
  // A grid centred on the origin, and rays straight down onto its lattice lines and vertices
  // with a denormal sideways component, starting a denormal distance off the line: 1 / d
  // overflows there, and the fuzzer found the box test and the triangle test disagreeing (a
  // miss where brute force hit). Every such ray must hit.
  MeshSoA grid = FlatGrid(4);
  for (float& x : grid.px) x -= 2.0f;
  for (float& y : grid.py) y -= 2.0f;
  const MeshSoA* list[] = {&grid};
  std::vector<Ray> rays;
  for (float off : {-1e-43f, 0.0f, 1e-43f, -1e-39f, 1e-39f})
    for (float slope : {2.4e-41f, -2.4e-41f, 1e-45f, 3e-39f, -1e-38f})
      for (float at : {-1.0f, 0.0f, 0.5f}) {
        rays.push_back({{at + off, off, 1.0f}, {slope, 0.0f, -1.0f}});
        rays.push_back({{off, at + off, 1.0f}, {0.0f, slope, -1.0f}, 0.5f, 1e30f});
        rays.push_back({{at + off, at + off, 1.0f}, {slope, slope, -1.0f}});
      }
  const Agreement got = ExpectAllKernelsMatch(list, {rays}, "denormal directions", kEveryWidth);
  EXPECT_EQ(got.hits, rays.size());
}

TEST_P(HostileGeometryPerTarget, AdversarialInputReachesTheDepthBound) {
  // Square triangles 8x smaller at each step, over the whole float range (2^124 down to
  // denormals): with 64 bins the SAH can only ever peel off the largest one, so without the
  // bound the tree would be as deep as there are triangles (91).
  MeshSoA m;
  std::vector<float> sizes;
  for (int e = 124; e > -149; e -= 3) {
    const float x = std::ldexp(1.0f, e), s = 0.5f * x;
    Triangle(&m, Vertex(&m, {x, 0, 0}), Vertex(&m, {x + s, 0, 0}), Vertex(&m, {x, s, s}));  // in y = z
    sizes.push_back(s);
  }
  const MeshSoA* list[] = {&m};
  const BinaryScene binary = BuildBinary(list);
  EXPECT_EQ(binary.bvh.max_depth, kBvhMaxDepth) << "the input should drive the builder to its bound";
  std::vector<Ray> rays;
  size_t findable = 0;
  for (size_t t = 0; t < m.TriangleCount(); ++t) {
    // Onto each triangle from one triangle size away (where the float test has the range,
    // these hit), and along the row of triangles, in their planes' direction: that ray
    // enters every box on the way down to the deepest leaf.
    const Vec3 c = (m.Position(m.i0[t]) + m.Position(m.i1[t]) + m.Position(m.i2[t])) / 3.0f;
    rays.push_back({{c.x, c.y, c.z + sizes[t]}, {0, 0, -1}});
    rays.push_back({{c.x, c.y - sizes[t], c.z}, {0, 1, 0}});
    findable += sizes[t] > 1e-30f && sizes[t] < 1e11f;
  }
  for (float eps : {0.0f, 1e-40f, 1e-20f, 1.0f}) rays.push_back({{-1, eps, eps}, {1, 0, 0}});
  const Agreement got = ExpectAllKernelsMatch(list, {rays}, "deep", kEveryWidth);
  EXPECT_GE(got.hits, findable);
  for (int width : kWideWidths)
    EXPECT_LE(Accel::Build(list, AccelOptions{width}).stats().max_depth, kBvhMaxDepth) << width;
}

LANES_INSTANTIATE_PER_SIMD_TARGET(HostileGeometryPerTarget);

// 16 million tiny triangles: a 4096 x 2048 grid of quads of side 2^-12 in the z = 0 plane.
// Where a ray straight down lands decides the triangle, so the answers are known without a
// quadratic brute force over 16M triangles.
TEST(HostileGeometryTest, SixteenMillionTinyTriangles) {
  // Under the sanitizers (several times the memory and time) a 1M-triangle grid stands in.
  const int nx = kSanitized ? 1024 : 4096, ny = kSanitized ? 512 : 2048;
  const float cell = 1.0f / 4096;
  MeshSoA m;
  m.px.resize(size_t(nx + 1) * (ny + 1));
  m.py.resize(m.px.size());
  m.pz.assign(m.px.size(), 0.0f);
  for (int y = 0; y <= ny; ++y)
    for (int x = 0; x <= nx; ++x) {
      m.px[size_t(y) * (nx + 1) + x] = float(x) * cell;
      m.py[size_t(y) * (nx + 1) + x] = float(y) * cell;
    }
  const size_t triangles = size_t(2) * nx * ny;
  m.i0.resize(triangles);
  m.i1.resize(triangles);
  m.i2.resize(triangles);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const uint32_t a = uint32_t(y * (nx + 1) + x), b = a + 1, c = a + uint32_t(nx + 1), d = c + 1;
      const size_t t = 2 * (size_t(y) * nx + x);
      m.i0[t] = a, m.i1[t] = b, m.i2[t] = d;          // lower right: below the diagonal
      m.i0[t + 1] = a, m.i1[t + 1] = d, m.i2[t + 1] = c;  // upper left
    }
  if (!kSanitized) {
    ASSERT_EQ(triangles, size_t(16) << 20);
  }
  const MeshSoA* list[] = {&m};

  const auto start = std::chrono::steady_clock::now();
  const Accel accel = Accel::Build(list, AccelOptions{16});
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LE(accel.stats().max_depth, kBvhMaxDepth);
  EXPECT_EQ(accel.stats().triangles, triangles);

  // Rays at cell interiors, off the diagonal, so exactly one triangle is hit.
  Pcg32 rng(600, 4);
  RayBatch rays;
  std::vector<uint32_t> want;
  const size_t n = 4096;
  rays.Resize(n);
  for (size_t i = 0; i < n; ++i) {
    const int x = int(rng.NextU32() % uint32_t(nx)), y = int(rng.NextU32() % uint32_t(ny));
    const bool upper = i % 2;
    const float fx = upper ? 0.25f : 0.75f, fy = upper ? 0.75f : 0.25f;
    rays.Set(i, {{(float(x) + fx) * cell, (float(y) + fy) * cell, 1.0f}, {0, 0, -1}});
    want.push_back(uint32_t(2 * (size_t(y) * nx + x) + (upper ? 1 : 0)));
  }
  for (TraceKernel kernel : kAllKernels) {
    HitBatch hits;
    std::vector<uint8_t> occluded;
    accel.Intersect(rays, &hits, kernel);
    accel.Occluded(rays, &occluded, kernel);
    size_t wrong = 0;
    for (size_t i = 0; i < n; ++i) {
      wrong += hits.prim[i] != want[i] || !(std::fabs(hits.t[i] - 1.0f) <= 1e-6f) || !occluded[i];
      if (wrong == 1 && (hits.prim[i] != want[i] || !occluded[i]))
        ADD_FAILURE() << TraceKernelName(kernel) << " ray " << i << ": prim " << hits.prim[i] << ", want " << want[i];
    }
    EXPECT_EQ(wrong, 0u) << TraceKernelName(kernel);
  }
  // A few rays checked against brute force too, including grazing and diagonal ones.
  std::vector<Ray> probes = {{{0.3f, 0.2f, 1.0f}, {0.1f, 0.05f, -1.0f}},
                             {{-0.1f, 0.1f, 0.0f}, {1.0f, 0.0f, 0.0f}},
                             {{0.5f * cell, 0.5f * cell, 1.0f}, {0, 0, -1}},
                             {{0.125f, 0.125f, -1.0f}, {0.0f, 0.0f, 1.0f}}};
  const Reference ref = MakeReference(list, probes, /*with_binary_tree=*/false);
  HitBatch hits;
  std::vector<uint8_t> occluded;
  accel.Intersect(ref.rays, &hits, TraceKernel::kAuto);
  accel.Occluded(ref.rays, &occluded, TraceKernel::kAuto);
  ExpectSameAnswers(ref, hits, occluded, "16M probes");

  // It must also stay affordable on the CI machine (2 cores): the build in seconds, and the
  // peak memory under the budget the facade refuses against (200 bytes a triangle).
  if (!kSanitized) {
    EXPECT_LT(build_s, 60.0);
  }
  struct rusage usage {};
  ::getrusage(RUSAGE_SELF, &usage);
  RecordProperty("build_seconds", std::to_string(build_s));
  RecordProperty("max_rss_mib", std::to_string(usage.ru_maxrss / 1024));
  if (!kSanitized) {
    EXPECT_LT(uint64_t(usage.ru_maxrss) * 1024, uint64_t(triangles) * 200 + (uint64_t(1) << 30));
  }
}

}  // namespace
}  // namespace lanes
