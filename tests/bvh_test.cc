// BVH traversal and the Accel facade against the brute-force reference, on generated meshes:
// random soups, closed subdivided cubes and spheres, grids, degenerate and extreme scenes, and
// edge-case rays. Also the watertight triangle test itself and leaf packing.

#include <gtest/gtest.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "accel/accel.h"
#include "harness/brute_force.h"
#include "accel/bvh_traversal.h"
#include "accel/leaf_triangles.h"
#include "core/rng.h"
#include "tests/wide_test_scenes.h"

namespace lanes {
namespace {

using wide_testing::BoundsOf;
using wide_testing::ClosedCube;
using wide_testing::kInf;
using wide_testing::kNaN;
using wide_testing::OnSphere;
using wide_testing::ToRayBatch;
using wide_testing::Triangle;
using wide_testing::Uniform3;
using wide_testing::Vertex;

// ---------------------------------------------------------------------------------------
// Meshes.

// n independent triangles of about `size` in [offset, offset + scale]^3.
MeshSoA Soup(size_t n, uint64_t seed, float scale = 1.0f, Vec3 offset = Vec3(0.0f),
             float size = 0.1f) {
  Pcg32 rng(seed, 11);
  MeshSoA m;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 c = Uniform3(rng);
    uint32_t v[3];
    for (uint32_t& k : v) {
      k = Vertex(&m, offset + (c + (Uniform3(rng) - Vec3(0.5f)) * size) * scale);
    }
    Triangle(&m, v[0], v[1], v[2]);
  }
  return m;
}

// An icosphere of radius ~1 (icosahedron, `levels` rounds of 4-way subdivision).
MeshSoA Sphere(int levels) {
  MeshSoA m;
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  const Vec3 base[12] = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (const Vec3& v : base) Vertex(&m, Normalize(v));
  std::vector<std::array<uint32_t, 3>> faces = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      auto key = std::minmax(a, b);
      auto [it, inserted] = mid.try_emplace(key, 0);
      if (inserted) it->second = Vertex(&m, Normalize((m.Position(a) + m.Position(b)) * 0.5f));
      return it->second;
    };
    std::vector<std::array<uint32_t, 3>> next;
    for (const auto& f : faces) {
      const uint32_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    faces = std::move(next);
  }
  for (const auto& f : faces) Triangle(&m, f[0], f[1], f[2]);
  return m;
}

// g x g quads in the z = 0 plane over [0, 1]^2, shared vertices.
MeshSoA Grid(int g) {
  MeshSoA m;
  for (int y = 0; y <= g; ++y) {
    for (int x = 0; x <= g; ++x) Vertex(&m, {float(x) / float(g), float(y) / float(g), 0.0f});
  }
  for (int y = 0; y < g; ++y) {
    for (int x = 0; x < g; ++x) {
      const uint32_t a = uint32_t(y * (g + 1) + x), b = a + 1, c = a + uint32_t(g) + 1, d = c + 1;
      Triangle(&m, a, b, d);
      Triangle(&m, a, d, c);
    }
  }
  return m;
}

// ---------------------------------------------------------------------------------------
// Rays.

// Rays from a box around `bounds` (grown by `margin` times its size) aimed at random points
// inside it; direction lengths vary, and some rays get a bounded [tnear, tfar].
std::vector<Ray> AimedRays(const BBox& bounds, size_t n, uint64_t seed, float margin = 1.0f) {
  Pcg32 rng(seed, 5);
  const Vec3 size = bounds.Extent();
  std::vector<Ray> rays;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 from = bounds.min - size * margin + Uniform3(rng) * size * (1 + 2 * margin);
    const Vec3 to = bounds.min + Uniform3(rng) * size;
    Ray r;
    r.origin = from;
    r.direction = (to - from) * (0.25f + 4.0f * rng.NextFloat());
    if (i % 4 == 1) {
      r.tnear = rng.NextFloat() * 0.3f;
      r.tfar = r.tnear + rng.NextFloat();
    }
    rays.push_back(r);
  }
  return rays;
}

// Rays starting inside `bounds` in uniformly random directions.
std::vector<Ray> InsideRays(const BBox& bounds, size_t n, uint64_t seed) {
  Pcg32 rng(seed, 6);
  std::vector<Ray> rays;
  for (size_t i = 0; i < n; ++i) {
    Ray r;
    r.origin = bounds.min + Uniform3(rng) * bounds.Extent();
    r.direction = OnSphere(rng);
    rays.push_back(r);
  }
  return rays;
}

// Rays with one or two direction components exactly +0 or -0, from inside and outside.
std::vector<Ray> AxisParallelRays(const BBox& bounds, size_t n, uint64_t seed) {
  Pcg32 rng(seed, 9);
  std::vector<Ray> rays;
  const Vec3 size = bounds.Extent();
  for (size_t i = 0; i < n; ++i) {
    Ray r;
    r.origin = bounds.min - size * 0.5f + Uniform3(rng) * size * 2.0f;
    Vec3 d = OnSphere(rng);
    const int zeros = 1 + int(i % 2);
    for (int z = 0; z < zeros; ++z) d[int((i / 2 + z) % 3)] = (i / 6) % 2 ? -0.0f : 0.0f;
    if (d.x == 0 && d.y == 0 && d.z == 0) d.x = 1.0f;
    r.direction = d;
    rays.push_back(r);
  }
  return rays;
}

// ---------------------------------------------------------------------------------------
// Comparison with the reference.

struct Compared {
  size_t hits = 0;
  size_t occluded = 0;
  size_t near_ties = 0;
};

// The BVH's float answers against the double-precision reference (harness/brute_force.h):
// the same triangle at t, u, v within float rounding, or where rounding decides (a ray
// within rounding of an edge, or of tnear or tfar) another triangle the ray may meet there,
// never one behind a certain hit. A different triangle is a near-tie (a ray through a shared
// edge). Returns counts so callers can check the rays did not all miss.
Compared ExpectMatchesBruteForce(const Accel& accel, std::span<const MeshSoA* const> meshes,
                                 const std::vector<Ray>& rays, const std::string& what) {
  const RayBatch batch = ToRayBatch(rays);
  HitBatch got;
  std::vector<uint8_t> got_occ;
  accel.Intersect(batch, &got);
  accel.Occluded(batch, &got_occ);
  std::vector<RayVerdict> verdicts;
  for (const Ray& r : rays) verdicts.push_back(BruteForceJudge(meshes, r));
  EXPECT_EQ(got.size(), rays.size());
  EXPECT_EQ(got_occ.size(), rays.size());
  Compared c;
  int failures = 0;
  for (size_t i = 0; i < rays.size() && failures < 10; ++i) {
    const bool ok = verdicts[i].AcceptsClosest({got.t[i], got.u[i], got.v[i], got.prim[i]}) &&
                    verdicts[i].AcceptsOccluded(got_occ[i] != 0);
    const TriangleHit want = verdicts[i].closest();
    c.near_ties += ok && got.prim[i] != want.prim && got.prim[i] != kInvalidPrim && want.Hit();
    if (!ok) {
      ++failures;
      const Ray& r = rays[i];
      ADD_FAILURE() << what << " ray " << i << " o=(" << r.origin.x << "," << r.origin.y << ","
                    << r.origin.z << ") d=(" << r.direction.x << "," << r.direction.y << ","
                    << r.direction.z << ") [" << r.tnear << "," << r.tfar << "]: bvh prim "
                    << got.prim[i] << " t " << got.t[i] << " occ " << int(got_occ[i])
                    << ", brute prim " << want.prim << " t " << want.t << " occ " << int(want.Hit());
    }
    // Contract of the batch form.
    if (got.prim[i] == kInvalidPrim) {
      EXPECT_EQ(got.t[i], kInf) << what << " ray " << i;
    } else {
      ++c.hits;
      EXPECT_GE(got.t[i], rays[i].tnear);
      EXPECT_LE(got.t[i], rays[i].tfar);
      EXPECT_EQ(got_occ[i], 1) << what << " ray " << i << ": a closest hit but not occluded";
    }
    c.occluded += got_occ[i];
  }
  return c;
}

Accel BuildOne(const MeshSoA& mesh) {
  const MeshSoA* list[] = {&mesh};
  return Accel::Build(list);
}

// ---------------------------------------------------------------------------------------
// The watertight triangle test.

PreparedRay Prepared(const Ray& r) {
  PreparedRay p;
  EXPECT_TRUE(PrepareRay(r, &p));
  return p;
}

bool HitTriangle(const Ray& ray, Vec3 a, Vec3 b, Vec3 c, float* t, float* u, float* v) {
  const PreparedRay r = Prepared(ray);
  const float p0[3] = {a.x, a.y, a.z}, p1[3] = {b.x, b.y, b.z}, p2[3] = {c.x, c.y, c.z};
  return IntersectTriangle(r, p0, p1, p2, t, u, v);
}

TEST(BvhTriangleTest, KnownHitAndBarycentrics) {
  Ray ray{{0.25f, 0.5f, 2.0f}, {0.0f, 0.0f, -2.0f}};
  float t, u, v;
  ASSERT_TRUE(HitTriangle(ray, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, &t, &u, &v));
  EXPECT_FLOAT_EQ(t, 1.0f);
  EXPECT_FLOAT_EQ(u, 0.25f);  // weight of corner 1 = (1, 0, 0)
  EXPECT_FLOAT_EQ(v, 0.5f);   // weight of corner 2 = (0, 1, 0)
  // Two-sided, and the winding does not change t.
  ray = {{0.25f, 0.5f, -2.0f}, {0.0f, 0.0f, 1.0f}};
  ASSERT_TRUE(HitTriangle(ray, {0, 0, 0}, {0, 1, 0}, {1, 0, 0}, &t, &u, &v));
  EXPECT_FLOAT_EQ(t, 2.0f);
  EXPECT_FLOAT_EQ(u, 0.5f);
  EXPECT_FLOAT_EQ(v, 0.25f);
  // Just outside an edge.
  ray = {{0.5f, 0.501f, 1.0f}, {0.0f, 0.0f, -1.0f}};
  EXPECT_FALSE(HitTriangle(ray, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, &t, &u, &v));
}

TEST(BvhTriangleTest, DegenerateTrianglesNeverHit) {
  const Ray ray{{0.1f, 0.0f, 1.0f}, {0.0f, 0.0f, -1.0f}};
  float t, u, v;
  EXPECT_FALSE(HitTriangle(ray, {0, 0, 0}, {1, 0, 0}, {0.5f, 0, 0}, &t, &u, &v));  // collinear
  EXPECT_FALSE(HitTriangle(ray, {0.1f, 0, 0}, {0.1f, 0, 0}, {0.1f, 0, 0}, &t, &u, &v));
  // A ray lying in the triangle's plane is degenerate too (det = 0).
  const Ray in_plane{{-1.0f, 0.2f, 0.0f}, {1.0f, 0.0f, 0.0f}};
  EXPECT_FALSE(HitTriangle(in_plane, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, &t, &u, &v));
}

// Double-precision Moller-Trumbore as an independent reference away from edges.
bool MollerTrumbore(const Ray& r, Vec3 a, Vec3 b, Vec3 c, double* t, double* u, double* v) {
  auto d3 = [](Vec3 p) { return std::array<double, 3>{p.x, p.y, p.z}; };
  auto sub = [](std::array<double, 3> p, std::array<double, 3> q) {
    return std::array<double, 3>{p[0] - q[0], p[1] - q[1], p[2] - q[2]};
  };
  auto cross = [](std::array<double, 3> p, std::array<double, 3> q) {
    return std::array<double, 3>{p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2],
                                 p[0] * q[1] - p[1] * q[0]};
  };
  auto dot = [](std::array<double, 3> p, std::array<double, 3> q) {
    return p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
  };
  const auto e1 = sub(d3(b), d3(a)), e2 = sub(d3(c), d3(a)), d = d3(r.direction);
  const auto p = cross(d, e2);
  const double det = dot(e1, p);
  if (std::fabs(det) < 1e-30) return false;
  const auto s = sub(d3(r.origin), d3(a));
  *u = dot(s, p) / det;
  const auto q = cross(s, e1);
  *v = dot(d, q) / det;
  *t = dot(e2, q) / det;
  return true;
}

TEST(BvhTriangleTest, AgreesWithDoubleReferenceAwayFromEdges) {
  Pcg32 rng(21, 1);
  int hits = 0, checked = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 a = Uniform3(rng), b = Uniform3(rng), c = Uniform3(rng);
    Ray ray;
    ray.origin = Uniform3(rng) * 4.0f - Vec3(1.5f);
    ray.direction = Uniform3(rng) - ray.origin;
    double dt, du, dv;
    if (!MollerTrumbore(ray, a, b, c, &dt, &du, &dv)) continue;
    const double margin = std::min({du, dv, 1.0 - du - dv});
    float t, u, v;
    const bool hit = HitTriangle(ray, a, b, c, &t, &u, &v);
    if (margin > 1e-3) {
      ++checked;
      ASSERT_TRUE(hit) << "ray " << i;
      EXPECT_NEAR(t, dt, 1e-4 * std::max(1.0, std::fabs(dt)));
      EXPECT_NEAR(u, du, 1e-4);
      EXPECT_NEAR(v, dv, 1e-4);
      ++hits;
    } else if (margin < -1e-3) {
      ++checked;
      EXPECT_FALSE(hit) << "ray " << i;
    }
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(checked, 10000);
}

// ---------------------------------------------------------------------------------------
// Traversal against brute force.

TEST(BvhTraversalTest, RandomSoupsMatchBruteForce) {
  for (size_t n : {1u, 2u, 7u, 100u, 3000u}) {
    const MeshSoA mesh = Soup(n, 100 + n);
    const Accel accel = BuildOne(mesh);
    const MeshSoA* list[] = {&mesh};
    const BBox b = mesh.Bounds();
    const Compared c = ExpectMatchesBruteForce(accel, list, AimedRays(b, 3000, n), "soup");
    if (n >= 3000) {
      EXPECT_GT(c.hits, 1000u);
    }
    ExpectMatchesBruteForce(accel, list, InsideRays(b, 1000, n), "soup inside");
    ExpectMatchesBruteForce(accel, list, AxisParallelRays(b, 1000, n), "soup axis");
  }
}

TEST(BvhTraversalTest, SeveralMeshesUseGlobalPrimIndices) {
  const MeshSoA a = Soup(500, 1), empty, b = Soup(700, 2, 1.0f, Vec3(0.5f, 0, 0)), c = Sphere(2);
  const MeshSoA* list[] = {&a, &empty, &b, &c};
  const Accel accel = Accel::Build(list);
  EXPECT_EQ(accel.stats().triangles, 500u + 700u + c.TriangleCount());
  const Compared hits =
      ExpectMatchesBruteForce(accel, list, AimedRays(BoundsOf(list), 4000, 3), "meshes");
  EXPECT_GT(hits.hits, 2000u);
  // Hits on the last mesh carry its offset.
  RayBatch batch = ToRayBatch({Ray{{0, 0, 5}, {0, 0, -1}}});
  HitBatch hit;
  const MeshSoA* sphere_only[] = {&c};
  Accel::Build(sphere_only).Intersect(batch, &hit);
  const uint32_t local = hit.prim[0];
  ASSERT_NE(local, kInvalidPrim);
  HitBatch all_hit;
  const MeshSoA* moved[] = {&a, &empty, &c};  // sphere now after 500 triangles
  Accel::Build(moved).Intersect(batch, &all_hit);
  EXPECT_EQ(all_hit.prim[0], 500u + local);
}

TEST(BvhTraversalTest, ClosedMeshesFromInsideAndOutside) {
  for (const MeshSoA& mesh : {ClosedCube(6), Sphere(3)}) {
    const Accel accel = BuildOne(mesh);
    const MeshSoA* list[] = {&mesh};
    BBox inner;
    inner.Extend(Vec3(-0.5f));
    inner.Extend(Vec3(0.5f));
    const std::vector<Ray> inside = InsideRays(inner, 3000, 7);
    const Compared c = ExpectMatchesBruteForce(accel, list, inside, "closed inside");
    EXPECT_EQ(c.hits, inside.size()) << "a ray from inside a closed mesh escaped";
    EXPECT_EQ(c.occluded, inside.size());
    ExpectMatchesBruteForce(accel, list, AimedRays(mesh.Bounds(), 3000, 8), "closed outside");
    BBox center;  // axis rays start within twice this box: inside both meshes
    center.Extend(Vec3(-0.25f));
    center.Extend(Vec3(0.25f));
    const std::vector<Ray> axis = AxisParallelRays(center, 1000, 9);
    const Compared ca = ExpectMatchesBruteForce(accel, list, axis, "closed axis");
    EXPECT_EQ(ca.hits, axis.size());
  }
}

TEST(BvhTraversalTest, GrazingRays) {
  const MeshSoA grid = Grid(16), cube = ClosedCube(4);
  std::vector<Ray> grid_rays, cube_rays;
  Pcg32 rng(31, 2);
  for (int i = 0; i < 500; ++i) {
    // In the grid's plane, across it and along its grid lines.
    const float y = float(i % 17) / 16.0f;
    grid_rays.push_back({{-0.5f, y, 0.0f}, {1.0f, 0.0f, 0.0f}});
    grid_rays.push_back({{-0.5f, rng.NextFloat(), 0.0f}, {1.0f, rng.NextFloat() - 0.5f, 0.0f}});
    // Skimming just above it.
    grid_rays.push_back({{-0.5f, rng.NextFloat(), 1e-6f}, {1.0f, 0.1f, -1e-6f}});
    // Along the cube's faces and edges, and tangent to them from outside.
    const float s = 2.0f * rng.NextFloat() - 1.0f;
    cube_rays.push_back({{-2.0f, s, 1.0f}, {1.0f, 0.0f, 0.0f}});
    cube_rays.push_back({{-2.0f, 1.0f, 1.0f}, {1.0f, 0.0f, 0.0f}});
    cube_rays.push_back({{-2.0f, 1.0f, s}, {1.0f, 0.0f, -0.0f}});
    cube_rays.push_back({{-2.0f, -2.0f, s}, {1.0f, 1.0f, 0.0f}});  // through the edge x=y=-1
  }
  const MeshSoA* g[] = {&grid};
  const MeshSoA* c[] = {&cube};
  ExpectMatchesBruteForce(Accel::Build(g), g, grid_rays, "grazing grid");
  ExpectMatchesBruteForce(Accel::Build(c), c, cube_rays, "grazing cube");
}

TEST(BvhTraversalTest, InvalidRaysMissAndNeverHang) {
  const MeshSoA mesh = Sphere(2);
  const Accel accel = BuildOne(mesh);
  const Vec3 o(0.0f, 0.0f, 3.0f), d(0.0f, 0.0f, -1.0f);
  std::vector<Ray> rays;
  for (int k = 0; k < 3; ++k) {
    for (float bad : {kNaN, kInf, -kInf}) {
      Ray r{o, d};
      r.origin[k] = bad;
      rays.push_back(r);
      r = {o, d};
      r.direction[k] = bad;
      rays.push_back(r);
    }
  }
  rays.push_back({o, Vec3(0.0f)});     // zero direction
  rays.push_back({o, d, 2.0f, 1.0f});  // tfar < tnear
  rays.push_back({o, d, kNaN, kInf});  // NaN tnear
  rays.push_back({o, d, 0.0f, kNaN});  // NaN tfar
  rays.push_back({o, d, kInf, kInf});  // empty at infinity
  rays.push_back({o, d, -kInf, -kInf});
  rays.push_back({{kNaN, kNaN, kNaN}, {kNaN, kNaN, kNaN}, kNaN, kNaN});
  const RayBatch batch = ToRayBatch(rays);
  HitBatch hits;
  std::vector<uint8_t> occluded;
  accel.Intersect(batch, &hits);
  accel.Occluded(batch, &occluded);
  for (size_t i = 0; i < rays.size(); ++i) {
    EXPECT_EQ(hits.prim[i], kInvalidPrim) << "ray " << i;
    EXPECT_EQ(hits.t[i], kInf) << "ray " << i;
    EXPECT_EQ(occluded[i], 0) << "ray " << i;
  }
  const MeshSoA* list[] = {&mesh};
  ExpectMatchesBruteForce(accel, list, rays, "invalid");
}

TEST(BvhTraversalTest, IntervalIsInclusiveAndRespected) {
  MeshSoA tri;
  Triangle(&tri, Vertex(&tri, {0, 0, 0}), Vertex(&tri, {1, 0, 0}),
              Vertex(&tri, {0, 1, 0}));
  const Accel accel = BuildOne(tri);
  const Vec3 o(0.25f, 0.25f, 1.0f), d(0, 0, -1);
  const float below = std::nextafter(1.0f, 0.0f), above = std::nextafter(1.0f, 2.0f);
  const std::vector<Ray> rays = {{o, d, 0.0f, 1.0f},   {o, d, 1.0f, 1.0f},  {o, d, 1.0f, kInf},
                                 {o, d, 0.0f, below},  {o, d, above, kInf}, {o, d, -kInf, kInf},
                                 {o, -d, -kInf, kInf}, {o, -d, 0.0f, kInf}, {o, -d, -2.0f, 0.0f}};
  const std::vector<bool> expect = {true, true, true, false, false, true, true, false, true};
  const RayBatch batch = ToRayBatch(rays);
  HitBatch hits;
  std::vector<uint8_t> occluded;
  accel.Intersect(batch, &hits);
  accel.Occluded(batch, &occluded);
  for (size_t i = 0; i < rays.size(); ++i) {
    EXPECT_EQ(hits.prim[i] != kInvalidPrim, expect[i]) << "ray " << i;
    EXPECT_EQ(occluded[i] != 0, expect[i]) << "ray " << i;
    if (expect[i]) {
      EXPECT_FLOAT_EQ(std::fabs(hits.t[i]), 1.0f) << "ray " << i;
    }
  }
  // Closest means smallest t in the interval: a ray through a sphere hits the near side,
  // or the far side when tnear is past the near one.
  const MeshSoA sphere = Sphere(3);
  const Accel s = BuildOne(sphere);
  const RayBatch through = ToRayBatch({{{0, 0, -3}, {0, 0, 1}},
                                    {{0, 0, -3}, {0, 0, 1}, 3.0f, kInf},
                                    {{0, 0, -3}, {0, 0, 1}, 0.0f, 1.5f}});
  s.Intersect(through, &hits);
  EXPECT_NEAR(hits.t[0], 2.0f, 0.01f);
  EXPECT_NEAR(hits.t[1], 4.0f, 0.01f);
  EXPECT_EQ(hits.prim[2], kInvalidPrim);
}

// ---------------------------------------------------------------------------------------
// Watertightness: rays aimed exactly at shared vertices and at points on shared edges of a
// closed mesh must hit, from inside and from outside. A non-watertight test (Moller-Trumbore
// in float) lets a fraction of these through.

void ExpectAllHit(const MeshSoA& mesh, const std::vector<Ray>& rays, const std::string& what) {
  const Accel accel = BuildOne(mesh);
  const MeshSoA* list[] = {&mesh};
  const Compared c = ExpectMatchesBruteForce(accel, list, rays, what);
  EXPECT_EQ(c.hits, rays.size()) << what << ": " << rays.size() - c.hits << " rays slipped through";
  EXPECT_EQ(c.occluded, rays.size()) << what;
}

// Rays through every vertex and through points along every edge of `mesh`, from each of
// `origins` (inside) and from far outside along the same lines.
std::vector<Ray> EdgeAndVertexRays(const MeshSoA& mesh, const std::vector<Vec3>& origins) {
  std::vector<Vec3> targets;
  for (size_t v = 0; v < mesh.VertexCount(); ++v) targets.push_back(mesh.Position(uint32_t(v)));
  Pcg32 rng(41, 3);
  for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
    const uint32_t c[3] = {mesh.i0[t], mesh.i1[t], mesh.i2[t]};
    for (int e = 0; e < 3; ++e) {
      const Vec3 a = mesh.Position(c[e]), b = mesh.Position(c[(e + 1) % 3]);
      for (float s : {0.5f, 1.0f / 3.0f, rng.NextFloat()}) targets.push_back(a + (b - a) * s);
    }
  }
  std::vector<Ray> rays;
  for (const Vec3& o : origins) {
    for (const Vec3& p : targets) {
      rays.push_back({o, p - o});
      rays.push_back({o + (p - o) * 4.0f, o - p});  // from outside, back through p
    }
  }
  return rays;
}

TEST(BvhWatertightTest, SharedEdgesAndVerticesOfACube) {
  const MeshSoA cube = ClosedCube(5);
  ExpectAllHit(cube, EdgeAndVertexRays(cube, {{0, 0, 0}, {0.1f, -0.3f, 0.7f}}), "cube");
}

TEST(BvhWatertightTest, SharedEdgesAndVerticesOfASphere) {
  const MeshSoA sphere = Sphere(3);
  ExpectAllHit(sphere, EdgeAndVertexRays(sphere, {{0, 0, 0}, {0.3f, 0.2f, -0.1f}}), "sphere");
}

TEST(BvhWatertightTest, GridInteriorEdgesFromAbove) {
  // Not closed, but every interior edge and vertex is shared and must not leak.
  const MeshSoA grid = Grid(12);
  Pcg32 rng(43, 4);
  std::vector<Ray> rays;
  for (int y = 1; y < 12; ++y) {
    for (int x = 1; x < 12; ++x) {
      const Vec3 p(float(x) / 12.0f, float(y) / 12.0f, 0.0f);
      const Vec3 edge_x(p.x + rng.NextFloat() / 12.0f, p.y, 0.0f);
      const Vec3 diagonal = p + Vec3(1.0f / 12.0f, 1.0f / 12.0f, 0.0f) * rng.NextFloat();
      for (const Vec3& target : {p, edge_x, diagonal}) {
        const Vec3 from = target + Vec3(rng.NextFloat() - 0.5f, rng.NextFloat() - 0.5f, 1.0f);
        rays.push_back({from, target - from});
      }
    }
  }
  ExpectAllHit(grid, rays, "grid");
}

// ---------------------------------------------------------------------------------------
// The facade.

TEST(BvhFacadeTest, EmptySceneMissesEverything) {
  const MeshSoA empty;
  const MeshSoA* one_empty[] = {&empty};
  for (int k = 0; k < 2; ++k) {
    const Accel accel = k == 0 ? Accel::Build({}) : Accel::Build(one_empty);
    EXPECT_EQ(accel.stats().triangles, 0u);
    EXPECT_EQ(accel.stats().leaf_nodes, 0u);
    EXPECT_EQ(accel.stats().interior_nodes, 0u);
    const RayBatch batch = ToRayBatch(InsideRays(BBox{Vec3(-1.0f), Vec3(1.0f)}, 50, 1));
    HitBatch hits;
    std::vector<uint8_t> occluded;
    accel.Intersect(batch, &hits);
    accel.Occluded(batch, &occluded);
    ASSERT_EQ(hits.size(), 50u);
    for (size_t i = 0; i < 50; ++i) {
      EXPECT_EQ(hits.prim[i], kInvalidPrim);
      EXPECT_EQ(hits.t[i], kInf);
      EXPECT_EQ(occluded[i], 0);
    }
    // An empty batch is fine too.
    accel.Intersect(RayBatch{}, &hits);
    EXPECT_EQ(hits.size(), 0u);
  }
}

TEST(BvhFacadeTest, OneTriangle) {
  MeshSoA tri;
  Triangle(&tri, Vertex(&tri, {0, 0, 0}), Vertex(&tri, {1, 0, 0}),
              Vertex(&tri, {0, 1, 0}));
  const Accel accel = BuildOne(tri);
  EXPECT_EQ(accel.stats().leaf_nodes, 1u);
  EXPECT_EQ(accel.stats().interior_nodes, 0u);
  HitBatch hits;
  accel.Intersect(ToRayBatch({{{0.2f, 0.3f, 1.0f}, {0, 0, -1}}, {{0.8f, 0.3f, 1.0f}, {0, 0, -1}}}),
                  &hits);
  EXPECT_EQ(hits.prim[0], 0u);
  EXPECT_FLOAT_EQ(hits.t[0], 1.0f);
  EXPECT_FLOAT_EQ(hits.u[0], 0.2f);
  EXPECT_FLOAT_EQ(hits.v[0], 0.3f);
  EXPECT_EQ(hits.prim[1], kInvalidPrim);
  const MeshSoA* list[] = {&tri};
  ExpectMatchesBruteForce(accel, list, AimedRays(tri.Bounds(), 500, 2), "one triangle");
}

TEST(BvhFacadeTest, IdenticalTrianglesHitTheLowestIndex) {
  MeshSoA m;
  for (int i = 0; i < 1000; ++i) {
    Triangle(&m, Vertex(&m, {0, 0, 0}), Vertex(&m, {1, 0, 0}), Vertex(&m, {0, 1, 0}));
  }
  const Accel accel = BuildOne(m);
  HitBatch hits;
  accel.Intersect(ToRayBatch({{{0.2f, 0.3f, 1.0f}, {0, 0, -1}}}), &hits);
  EXPECT_EQ(hits.prim[0], 0u);
  const MeshSoA* list[] = {&m};
  BBox around = m.Bounds();
  around.Extend(Vec3(0.5f, 0.5f, 1.0f));
  around.Extend(Vec3(0.5f, 0.5f, -1.0f));
  const Compared c = ExpectMatchesBruteForce(accel, list, AimedRays(around, 300, 3), "same");
  EXPECT_GT(c.hits, 10u);
}

TEST(BvhFacadeTest, DegenerateScenes) {
  MeshSoA line, point, mixed = Soup(300, 5), plane = Grid(60);
  for (int i = 0; i < 2000; ++i) {
    const float x = float(i) * 0.001f;
    Triangle(&line, Vertex(&line, {x, 0, 0}), Vertex(&line, {x + 0.01f, 0, 0}),
                Vertex(&line, {x + 0.003f, 0, 0}));
    const uint32_t p = Vertex(&point, {0.5f, 0.5f, 0.5f});
    Triangle(&point, p, p, p);
    const uint32_t q = Vertex(&mixed, {0.5f, 0.5f, float(i) * 1e-4f});
    Triangle(&mixed, q, q, Vertex(&mixed, {0.6f, 0.5f, 0.5f}));  // zero-area slivers
  }
  for (const MeshSoA* m : {&line, &point, &mixed, &plane}) {
    const MeshSoA* list[] = {m};
    const Accel accel = Accel::Build(list);
    BBox b = m->Bounds();
    b.Extend(b.min - Vec3(0.1f));
    b.Extend(b.max + Vec3(0.1f));
    const Compared c = ExpectMatchesBruteForce(accel, list, AimedRays(b, 2000, 4), "degenerate");
    if (m == &line || m == &point) {
      EXPECT_EQ(c.hits, 0u);
    } else {
      EXPECT_GT(c.hits, 100u);
    }
    ExpectMatchesBruteForce(accel, list, AxisParallelRays(b, 500, 5), "degenerate axis");
  }
}

TEST(BvhFacadeTest, HugeAndTinyCoordinates) {
  for (float scale : {1e30f, 1e15f, 1e-15f, 1e-30f}) {
    const MeshSoA mesh = Soup(1000, 6, scale, Vec3(-0.5f * scale));
    const Accel accel = BuildOne(mesh);
    const MeshSoA* list[] = {&mesh};
    const Compared c =
        ExpectMatchesBruteForce(accel, list, AimedRays(mesh.Bounds(), 2000, 7), "scaled");
    // Edge functions overflow float beyond ~1e19 and underflow below ~1e-19, so only the
    // moderate scales can be expected to hit; the extreme ones must merely agree and not hang.
    if (scale == 1e15f || scale == 1e-15f) {
      EXPECT_GT(c.hits, 500u) << scale;
    }
  }
}

TEST(BvhFacadeTest, NonFiniteVerticesDoNotBreakTheRest) {
  MeshSoA mesh = Soup(500, 8);
  const uint32_t nan = Vertex(&mesh, {kNaN, 0.5f, 0.5f});
  const uint32_t inf = Vertex(&mesh, {0.5f, kInf, 0.5f});
  for (int i = 0; i < 50; ++i) Triangle(&mesh, nan, uint32_t(i), uint32_t(i + 1));
  for (int i = 0; i < 50; ++i) Triangle(&mesh, inf, uint32_t(i + 3), uint32_t(i + 7));
  const Accel accel = BuildOne(mesh);
  EXPECT_EQ(accel.stats().triangles, 600u);
  const std::vector<Ray> rays = AimedRays(Soup(500, 8).Bounds(), 2000, 9);
  HitBatch hits;
  accel.Intersect(ToRayBatch(rays), &hits);
  // Every reported hit is a real one on a finite triangle, and all of those are found.
  const MeshSoA finite = Soup(500, 8);
  const MeshSoA* finite_list[] = {&finite};
  size_t agree = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    if (hits.prim[i] != kInvalidPrim) {
      EXPECT_TRUE(std::isfinite(hits.t[i]));
    }
    agree += BruteForceJudge(finite_list, rays[i]).AcceptsClosest({hits.t[i], hits.u[i], hits.v[i], hits.prim[i]});
  }
  EXPECT_EQ(agree, rays.size());
}

TEST(BvhFacadeTest, StatsAreConsistent) {
  const MeshSoA mesh = Soup(5000, 10);
  // The binary tree's figures (wide trees: WideBvhTest.FacadeStatsForEachWidth).
  const MeshSoA* list[] = {&mesh};
  const Accel accel = Accel::Build(list, AccelOptions{2});
  const BvhStats& s = accel.stats();
  EXPECT_EQ(s.triangles, 5000u);
  EXPECT_EQ(s.interior_nodes + 1, s.leaf_nodes);
  EXPECT_DOUBLE_EQ(s.avg_tris_per_leaf, 5000.0 / double(s.leaf_nodes));
  EXPECT_EQ(s.bytes_per_node, 32u);
  EXPECT_EQ(s.bvh_bytes, (s.interior_nodes + s.leaf_nodes) * 32 + 5000u * 40u);
  EXPECT_EQ(s.bvh_width, 2);
  EXPECT_GT(s.max_depth, 5);
  EXPECT_LE(s.max_depth, 64);
  // At least the root's traversal plus one intersection; far below a single leaf of 5000.
  EXPECT_GT(s.sah_cost, 2.0);
  EXPECT_LT(s.sah_cost, 200.0);
  EXPECT_GT(s.build_ms, 0.0);
}

TEST(BvhFacadeTest, SameResultsForAnyThreadCount) {
  const MeshSoA mesh = Soup(40000, 11);
  const MeshSoA* list[] = {&mesh};
  const RayBatch batch = ToRayBatch(AimedRays(mesh.Bounds(), 2000, 12));
  BvhStats stats[2];
  HitBatch hits[2];
  int k = 0;
  for (int threads : {1, 2}) {
    tbb::task_arena arena(threads);
    arena.execute([&] {
      const Accel accel = Accel::Build(list);
      stats[k] = accel.stats();
      accel.Intersect(batch, &hits[k]);
    });
    ++k;
  }
  EXPECT_EQ(stats[0].interior_nodes, stats[1].interior_nodes);
  EXPECT_EQ(stats[0].max_depth, stats[1].max_depth);
  EXPECT_EQ(stats[0].sah_cost, stats[1].sah_cost);
  EXPECT_EQ(hits[0].prim, hits[1].prim);
  EXPECT_EQ(hits[0].t, hits[1].t);
}

TEST(BvhFacadeTest, ConcurrentQueriesMatchSerial) {
  const MeshSoA mesh = Sphere(4);
  const Accel accel = BuildOne(mesh);
  std::vector<RayBatch> batches;
  for (int i = 0; i < 32; ++i) batches.push_back(ToRayBatch(InsideRays(mesh.Bounds(), 500, 50 + i)));
  std::vector<HitBatch> serial(batches.size()), parallel(batches.size());
  std::vector<std::vector<uint8_t>> serial_occ(batches.size()), parallel_occ(batches.size());
  for (size_t i = 0; i < batches.size(); ++i) {
    accel.Intersect(batches[i], &serial[i]);
    accel.Occluded(batches[i], &serial_occ[i]);
  }
  tbb::parallel_for(size_t{0}, batches.size(), [&](size_t i) {
    accel.Intersect(batches[i], &parallel[i]);
    accel.Occluded(batches[i], &parallel_occ[i]);
  });
  for (size_t i = 0; i < batches.size(); ++i) {
    EXPECT_EQ(serial[i].prim, parallel[i].prim);
    EXPECT_EQ(serial[i].t, parallel[i].t);
    EXPECT_EQ(serial_occ[i], parallel_occ[i]);
  }
}

TEST(BvhLeafTrianglesTest, PacksInLeafOrderWithGlobalIds) {
  const MeshSoA a = Soup(3, 1), empty, b = Soup(4, 2);
  const MeshSoA* list[] = {&a, &empty, &b};
  const std::vector<uint32_t> offsets = MeshTriangleOffsets(list);
  EXPECT_EQ(offsets, (std::vector<uint32_t>{0, 3, 3, 7}));
  const std::vector<uint32_t> order = {6, 0, 3, 2, 5, 1, 4};
  const LeafTriangles tris = PackLeafTriangles(list, offsets, order);
  ASSERT_EQ(tris.size(), order.size());
  for (size_t j = 0; j < order.size(); ++j) {
    const MeshSoA& m = order[j] < 3 ? a : b;
    const uint32_t local = order[j] < 3 ? order[j] : order[j] - 3;
    EXPECT_EQ(tris.prim[j], order[j]);
    EXPECT_EQ(Vec3(tris.v0x[j], tris.v0y[j], tris.v0z[j]), m.Position(m.i0[local]));
    EXPECT_EQ(Vec3(tris.v1x[j], tris.v1y[j], tris.v1z[j]), m.Position(m.i1[local]));
    EXPECT_EQ(Vec3(tris.v2x[j], tris.v2y[j], tris.v2z[j]), m.Position(m.i2[local]));
  }
  EXPECT_EQ(tris.Bytes(), 7u * 40u);
}

}  // namespace
}  // namespace lanes
