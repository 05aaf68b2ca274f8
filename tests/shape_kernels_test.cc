// Analytic shapes (sphere, disk, cylinder) in the BVH beside triangles: every kernel and BVH
// width, on every SIMD target, against the long-double reference (harness/shape_reference.h)
// on random rays, rays grazing silhouettes, rims and tube ends, and rays from inside; closest
// and any hit; hit distance, uv, and the surface point and normal the scene rebuilds from
// them. The kernels must also agree with one another bit for bit.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "accel/wide_bvh.h"
#include "geometry/analytic_shape.h"
#include "tests/simd_target_param.h"
#include "tests/wide_test_scenes.h"

namespace lanes {
namespace {

using namespace wide_testing;

Transform MatrixTransform(const Matrix4& m) {
  Transform t;
  EXPECT_TRUE(Transform::FromMatrix(m, &t));
  return t;
}

/// A random rotation (about a random axis) times a uniform scale, then a translation.
Transform RandomSimilarity(Pcg32& rng, float scale_lo, float scale_hi, Vec3 at) {
  const Vec3 axis = OnSphere(rng);
  const float s = scale_lo + (scale_hi - scale_lo) * rng.NextFloat();
  return MatrixTransform(TranslateMatrix(at) * RotateMatrix(360.0 * rng.NextFloat(), axis) * ScaleMatrix(Vec3(s)));
}

/// `n` of each kind in the unit cube: spheres (some placed by their centre and radius, some
/// by to_world), disks (some squashed into ellipses) and tubes.
std::vector<AnalyticShape> RandomShapes(int n, uint64_t seed) {
  Pcg32 rng(seed, 41);
  std::vector<AnalyticShape> shapes;
  for (int i = 0; i < n; ++i) {
    const Vec3 c = Uniform3(rng);
    if (i % 2 == 0) {
      shapes.push_back(AnalyticShape::Sphere(c, 0.03f + 0.15f * rng.NextFloat()));
    } else {
      shapes.push_back(AnalyticShape::Sphere(Vec3(0.0f), 1.0f, RandomSimilarity(rng, 0.03f, 0.18f, c), i % 3 == 0));
    }
    const Matrix4 squash = ScaleMatrix({1.0f, i % 2 ? 0.6f : 1.0f, 1.0f});
    shapes.push_back(AnalyticShape::Disk(
        MatrixTransform(RandomSimilarity(rng, 0.05f, 0.2f, Uniform3(rng)).matrix() * squash), i % 2 == 1));
    const Vec3 p0 = Uniform3(rng), p1 = p0 + OnSphere(rng) * (0.05f + 0.3f * rng.NextFloat());
    shapes.push_back(AnalyticShape::Cylinder(p0, p1, 0.02f + 0.1f * rng.NextFloat(),
                                             i % 2 ? RandomSimilarity(rng, 0.7f, 1.3f, Vec3(0.1f)) : Transform()));
  }
  return shapes;
}

/// The shape's world centre, radius and axes as the tests read them off its matrix.
struct Placement {
  Vec3 origin, axis[3];
  float radius;
};
Placement PlacementOf(const AnalyticShape& s) {
  const Matrix4& m = s.to_world.matrix();
  Placement p;
  p.origin = Vec3(float(m(0, 3)), float(m(1, 3)), float(m(2, 3)));
  for (int c = 0; c < 3; ++c) p.axis[c] = Vec3(float(m(0, c)), float(m(1, c)), float(m(2, c)));
  p.radius = Length(p.axis[0]);
  return p;
}

/// Rays grazing each shape's silhouette (spheres, tubes) or rim (disks), just inside, on and
/// just outside, and rays from inside spheres and tubes; some with tnear past the near side.
std::vector<Ray> BoundaryRays(const std::vector<AnalyticShape>& shapes, int per_shape, uint64_t seed) {
  Pcg32 rng(seed, 43);
  std::vector<Ray> rays;
  const float offsets[] = {-1e-3f, -1e-5f, -1e-7f, 0.0f, 1e-7f, 1e-5f, 1e-3f};
  for (const AnalyticShape& s : shapes) {
    const Placement p = PlacementOf(s);
    for (int k = 0; k < per_shape; ++k) {
      const float delta = offsets[k % 7];
      const float phi = 2.0f * kPi * rng.NextFloat();
      if (s.kind == ShapeKind::kSphere) {
        const Vec3 d = OnSphere(rng);
        Vec3 w = Cross(d, OnSphere(rng));
        w = Normalize(w);
        const Vec3 on = p.origin + w * (p.radius * (1.0f + delta));
        rays.push_back({on - d * (3.0f * p.radius), d * (0.5f + rng.NextFloat())});
        // From inside, and from outside with tnear past the near side.
        rays.push_back({p.origin + OnSphere(rng) * (0.6f * p.radius * rng.NextFloat()), OnSphere(rng)});
        Ray through{p.origin - d * (2.0f * p.radius), d};
        through.tnear = 2.0f * p.radius;
        rays.push_back(through);
      } else if (s.kind == ShapeKind::kDisk) {
        const Vec3 rim = p.origin + (p.axis[0] * std::cos(phi) + p.axis[1] * std::sin(phi)) * (1.0f + delta);
        const Vec3 d = OnSphere(rng);
        rays.push_back({rim - d * 0.5f, d});
        rays.push_back({p.origin + p.axis[0] * (rng.NextFloat() - 0.5f) + p.axis[2] * 0.3f, OnSphere(rng)});
      } else {
        const Vec3 e0 = p.axis[0] / p.radius, e1 = p.axis[1] / p.radius, a = p.axis[2];
        const Vec3 radial = e0 * std::cos(phi) + e1 * std::sin(phi);
        const Vec3 tangent = e1 * std::cos(phi) - e0 * std::sin(phi);
        const float z = k % 5 == 0 ? (k % 2 ? 1.0f : 0.0f) + delta : rng.NextFloat();
        const Vec3 on = p.origin + a * z + radial * (p.radius * (1.0f + delta));
        const Vec3 d = tangent + Normalize(a) * (rng.NextFloat() - 0.5f);
        rays.push_back({on - d * (2.0f * p.radius), d});
        rays.push_back({p.origin + a * rng.NextFloat() + radial * (0.5f * p.radius * rng.NextFloat()), OnSphere(rng)});
        // Towards a tube end from outside, across the axis.
        rays.push_back({on - radial * (3.0f * p.radius), radial});
      }
    }
  }
  return rays;
}

/// The reference's verdicts on `rays` over the meshes' triangles and the shapes.
Reference ShapeReference(std::span<const MeshSoA* const> meshes, std::span<const AnalyticShape> shapes,
                         const std::vector<Ray>& rays) {
  Reference ref;
  ref.rays = ToRayBatch(rays);
  ref.hits.Resize(rays.size());
  ref.occluded.resize(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) {
    ref.verdicts.push_back(BruteForceJudge(meshes, shapes, rays[i]));
    const TriangleHit h = ref.verdicts.back().closest();
    ref.hits.t[i] = h.t, ref.hits.u[i] = h.u, ref.hits.v[i] = h.v, ref.hits.prim[i] = h.prim;
    ref.occluded[i] = h.Hit() ? 1 : 0;
  }
  return ref;  // no binary tree: it does not take shapes
}

/// The surface a shape hit rebuilds lies where the ray says, with the normal the shape's
/// geometry gives there (written here from the placement, not through SurfaceAt's code).
void ExpectSurfaceMatches(const AnalyticShape& s, const Ray& ray, const HitBatch& hits, size_t i,
                          const std::string& what) {
  const ShapeSurface surface = s.SurfaceAt(hits.u[i], hits.v[i]);
  const Vec3 along = ray.origin + ray.direction * hits.t[i];
  const Placement p = PlacementOf(s);
  const float size = p.radius + Length(p.axis[2]) + MaxComponent(Abs(along));
  EXPECT_LE(Length(surface.p - along), 2e-4f * size) << what << " ray " << i;
  Vec3 n;
  if (s.kind == ShapeKind::kSphere) {
    n = Normalize(surface.p - p.origin);
  } else if (s.kind == ShapeKind::kDisk) {
    // Perpendicular to both axes of the disk's plane, on the side of their cross product
    // for a right-handed to_world (all these are).
    n = Normalize(Cross(p.axis[0], p.axis[1]));
  } else {
    const Vec3 a = Normalize(p.axis[2]);
    const Vec3 q = surface.p - p.origin;
    n = Normalize(q - a * Dot(q, a));
  }
  if (s.flip_normals) n = -n;
  EXPECT_GE(Dot(n, surface.n), 1.0f - 1e-4f) << what << " ray " << i;
}

/// Triangles and shapes mixed: a soup of small triangles through the unit cube, the random
/// shapes, and small spheres of the triangles' size among them, so that leaves hold both.
struct MixedScene {
  MeshSoA soup = RandomSoup(2000, 5, 1.0f, Vec3(0.0f), 0.04f);
  std::vector<AnalyticShape> shapes = [] {
    std::vector<AnalyticShape> s = RandomShapes(6, 6);
    Pcg32 rng(7, 47);
    for (int i = 0; i < 60; ++i) s.push_back(AnalyticShape::Sphere(Uniform3(rng), 0.005f + 0.015f * rng.NextFloat()));
    return s;
  }();
};

class ShapeKernelsTest : public testing::SimdTargetTest {};

/// Every kernel and width on `ray_sets`: answers the reference accepts, bit-identical across
/// kernels and widths (ties aside), and shape surfaces that match. Returns the reference's
/// tallies.
Agreement ExpectShapeKernelsMatch(std::span<const MeshSoA* const> meshes,
                                  const std::vector<AnalyticShape>& shapes,
                                  const std::vector<std::vector<Ray>>& ray_sets, const std::string& what) {
  const uint32_t triangles = MeshTriangleOffsets(meshes).back();
  Agreement total;
  for (size_t set = 0; set < ray_sets.size(); ++set) {
    const Reference ref = ShapeReference(meshes, shapes, ray_sets[set]);
    HitBatch first;
    std::vector<uint8_t> first_occluded;
    for (int width : kWideWidths) {
      const Accel accel = Accel::Build(meshes, shapes, AccelOptions{width});
      EXPECT_EQ(accel.stats().shapes, shapes.size());
      for (TraceKernel kernel : kAllKernels) {
        const std::string label = Label(what + " set " + std::to_string(set), width, kernel);
        HitBatch hits;
        std::vector<uint8_t> occluded;
        accel.Intersect(ref.rays, &hits, kernel);
        accel.Occluded(ref.rays, &occluded, kernel);
        const Agreement a = ExpectSameAnswers(ref, hits, occluded, label);
        if (first.size() == 0) {
          first = hits;
          first_occluded = occluded;
          total.hits += a.hits;
          total.occluded += a.occluded;
          for (size_t i = 0; i < hits.size(); ++i) {
            if (hits.prim[i] != kInvalidPrim && hits.prim[i] >= triangles)
              ExpectSurfaceMatches(shapes[hits.prim[i] - triangles], ref.rays.Get(i), hits, i, label);
          }
          continue;
        }
        int failures = 0;
        for (size_t i = 0; i < hits.size() && failures < 5; ++i) {
          const bool same = hits.prim[i] == first.prim[i] && hits.t[i] == first.t[i] &&
                            hits.u[i] == first.u[i] && hits.v[i] == first.v[i];
          const bool tie = hits.prim[i] != first.prim[i] && hits.t[i] == first.t[i];
          if ((same || tie) && occluded[i] == first_occluded[i]) continue;
          ++failures;
          ADD_FAILURE() << label << ": ray " << i << " differs from the first kernel: prim " << hits.prim[i]
                        << " t " << hits.t[i] << " vs prim " << first.prim[i] << " t " << first.t[i];
        }
      }
    }
  }
  return total;
}

TEST_P(ShapeKernelsTest, ShapesAloneOnRandomAndBoundaryRays) {
  const std::vector<AnalyticShape> shapes = RandomShapes(12, 1);
  BBox b;
  for (const AnalyticShape& s : shapes) b.Extend(s.Bounds());
  const Agreement a = ExpectShapeKernelsMatch(
      {}, shapes, {TowardsBox(b, 1500, 2), FromInside(b, 500, 3), BoundaryRays(shapes, 14, 4),
                   Pinhole({0.5f, 0.5f, 3.0f}, {0.5f, 0.5f, 0.5f}, {0, 1, 0}, 0.4f, 33, 21)},
      "shapes");
  EXPECT_GT(a.hits, 1500u);
}

TEST_P(ShapeKernelsTest, MixedLeavesOfTrianglesAndShapes) {
  const MixedScene scene;
  const MeshSoA* list[] = {&scene.soup};
  const std::vector<AnalyticShape>& shapes = scene.shapes;
  BBox b = scene.soup.Bounds();
  for (const AnalyticShape& s : shapes) b.Extend(s.Bounds());
  const Agreement a = ExpectShapeKernelsMatch(
      list, shapes,
      {TowardsBox(b, 1500, 7), BoundaryRays(shapes, 7, 8), WithInvalid(TowardsBox(b, 200, 9)),
       Pinhole({2.5f, 1.7f, 3.0f}, {0.5f, 0.5f, 0.5f}, {0, 1, 0}, 0.35f, 40, 24)},
      "mixed");
  EXPECT_GT(a.hits, 1000u);
}

LANES_INSTANTIATE_PER_SIMD_TARGET(ShapeKernelsTest);

TEST(ShapeLeavesTest, LeavesHoldTrianglesAndShapesTogether) {
  const MixedScene scene;
  const MeshSoA* list[] = {&scene.soup};
  const std::vector<AnalyticShape>& shapes = scene.shapes;
  const std::vector<uint32_t> offsets = MeshTriangleOffsets(list);
  TreeVector<BBox> boxes;
  TreeVector<Vec3> centroids;
  ComputePrimitiveBounds(list, offsets, &boxes, &centroids);
  AppendShapeBounds(shapes, &boxes, &centroids);
  BinnedSahConfig config;
  config.leaf_threshold = kMaxLeafTriangles;
  const Bvh2 bvh = BuildBinnedSah(boxes, centroids, config);
  CollapseOptions options;
  options.width = 8;
  const WideBvh wide = CollapseBvh(bvh, list, offsets, options, shapes);
  // Every primitive exactly once, the shapes' records naming their shape, and some leaf
  // with both kinds.
  std::vector<int> seen(offsets.back() + shapes.size(), 0);
  int mixed = 0;
  std::vector<uint32_t> pending = {wide.root};
  while (!pending.empty()) {
    const uint32_t ref = pending.back();
    pending.pop_back();
    if (!IsLeafRef(ref)) {
      const WideNode<8>& node = wide.Nodes<8>()[ref];
      for (int k = 0; k < ChildCount(node); ++k) pending.push_back(node.child[k]);
      continue;
    }
    uint32_t tri_ref = ref, shape_count = 0;
    if (HasShapes(ref)) {
      const ShapeLeafHeader h = LeafHeader(wide.blocks.data(), ref);
      tri_ref = h.triangles;
      shape_count = h.shape_count;
      for (uint32_t k = 0; k < h.shape_count; ++k) {
        const ShapeRecord r = LeafShape(wide.blocks.data(), ref, h, k);
        ASSERT_GE(r.prim, offsets.back());
        ASSERT_LT(r.prim - offsets.back(), shapes.size());
        EXPECT_EQ(r.kind, uint32_t(shapes[r.prim - offsets.back()].kind));
        ++seen[r.prim];
      }
      mixed += tri_ref != 0;
      EXPECT_EQ(LeafTriangleCount(ref), (tri_ref ? LeafTriangleCount(tri_ref) : 0) + shape_count);
    }
    if (tri_ref == 0) continue;
    for (uint32_t k = 0; k < LeafTriangleCount(tri_ref); ++k) {
      const uint32_t prim = LeafPrim(wide.blocks.data(), tri_ref, k);
      ASSERT_LT(prim, offsets.back());
      ++seen[prim];
    }
  }
  for (size_t p = 0; p < seen.size(); ++p) ASSERT_EQ(seen[p], 1) << "prim " << p;
  EXPECT_GT(mixed, 0);
}

TEST(ShapeLeavesTest, BinaryTreeRefusesShapes) {
  const std::vector<AnalyticShape> shapes = {AnalyticShape::Sphere(Vec3(0.0f), 1.0f)};
  EXPECT_THROW(Accel::Build({}, shapes, AccelOptions{2}), Error);
}

}  // namespace
}  // namespace lanes
