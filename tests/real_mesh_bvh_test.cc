// The BVH against the double-precision brute force on real meshes: the bundled knot always, and the shared
// scanned meshes (bunny, teapot, dragon levels) when ../shared is beside the project.
#include <gtest/gtest.h>

#include <filesystem>

#include "accel/accel.h"
#include "harness/brute_force.h"
#include "core/rng.h"
#include "geometry/obj_loader.h"

namespace lanes {
namespace {

/// Rays from random points around the mesh towards random points inside its box.
RayBatch RaysAround(const MeshSoA& mesh, size_t n, uint64_t seed) {
  const BBox b = mesh.Bounds();
  const Vec3 e = b.Extent(), c = b.Center();
  Pcg32 rng(seed, 7);
  RayBatch rays;
  rays.Resize(n);
  for (size_t i = 0; i < n; ++i) {
    auto r3 = [&] { return Vec3(rng.NextFloat(), rng.NextFloat(), rng.NextFloat()); };
    const Vec3 origin = c + (r3() - Vec3(0.5f)) * e * 3.0f;
    const Vec3 target = b.min + r3() * e;
    const float tfar = (i % 3 == 0) ? Length(target - origin) : std::numeric_limits<float>::infinity();
    rays.Set(i, Ray{origin, Normalize(target - origin), 0.0f, tfar});
  }
  return rays;
}

void CheckMesh(const std::string& path, size_t ray_count) {
  SCOPED_TRACE(path);
  MeshSoA mesh = LoadObj(path);
  const MeshSoA* list[] = {&mesh};
  Accel accel = Accel::Build(list);
  RayBatch rays = RaysAround(mesh, ray_count, 42);
  HitBatch hits;
  accel.Intersect(rays, &hits);
  std::vector<uint8_t> occluded;
  accel.Occluded(rays, &occluded);
  size_t hit_count = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    // The same triangle at the same t, u, v up to float rounding, or - within rounding of an
    // edge - its neighbour (RayVerdict).
    const RayVerdict verdict = BruteForceJudge(list, rays.Get(i));
    const TriangleHit want = verdict.closest();
    ASSERT_TRUE(verdict.AcceptsClosest({hits.t[i], hits.u[i], hits.v[i], hits.prim[i]}))
        << "ray " << i << ": prim " << hits.prim[i] << " t " << hits.t[i] << ", reference prim " << want.prim
        << " t " << want.t;
    hit_count += hits.prim[i] != kInvalidPrim;
    ASSERT_TRUE(verdict.AcceptsOccluded(occluded[i] != 0)) << "ray " << i << ": occluded " << int(occluded[i]);
  }
  EXPECT_GT(hit_count, ray_count / 10);  // the rays really test something
}

TEST(RealMeshBvh, BundledKnotMatchesBruteForce) {
  CheckMesh(std::string(LANES_SOURCE_DIR) + "/scenes/default/knot.obj", 3000);
}

TEST(RealMeshBvh, SharedScannedMeshesMatchBruteForce) {
  const std::filesystem::path shared = std::filesystem::path(LANES_SOURCE_DIR) / ".." / "shared" / "scenes";
  const char* meshes[] = {"bunny/bunny-small.obj", "teapot/teapot.obj", "dragon/dragon_vrip_res4.obj"};
  int found = 0;
  for (const char* m : meshes) {
    const auto path = shared / m;
    if (!std::filesystem::exists(path)) continue;
    ++found;
    CheckMesh(path.string(), 1000);
  }
  if (found == 0) GTEST_SKIP() << "no ../shared/scenes beside the project";
}

}  // namespace
}  // namespace lanes
