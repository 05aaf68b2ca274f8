// The wavefront's work queues (one Push writing every field, Close trimming to the items
// pushed), the secondary-ray spawn helpers, and each integrator's own scratch.

#include "render/integrators/work_queues.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <typeinfo>

#include "render/integrators/integrator.h"
#include "render/integrators/spawn_ray.h"
#include "scene/property_list.h"

namespace lanes {
namespace {

Ray TestRay(float k) { return Ray{Vec3(k, 2 * k, 3 * k), Vec3(0, 0, 1), 0.5f * k, 10 * k}; }

void ExpectSameRay(const Ray& a, const Ray& b) {
  EXPECT_EQ(a.origin.x, b.origin.x);
  EXPECT_EQ(a.origin.y, b.origin.y);
  EXPECT_EQ(a.origin.z, b.origin.z);
  EXPECT_EQ(a.direction.x, b.direction.x);
  EXPECT_EQ(a.direction.y, b.direction.y);
  EXPECT_EQ(a.direction.z, b.direction.z);
  EXPECT_EQ(a.tnear, b.tnear);
  EXPECT_EQ(a.tfar, b.tfar);
}

TEST(WorkQueues, PathQueuePushWritesEveryFieldAndCloseTrims) {
  PathQueue q;
  q.Reset(8);
  EXPECT_EQ(q.size(), 0u);
  for (int i = 0; i < 3; ++i)
    q.Push(PathItem{TestRay(float(i + 1)), Vec3(float(i)), uint32_t(10 + i), 0.25f * i, i == 1, 1.5f + i});
  EXPECT_EQ(q.size(), 3u);
  q.Close();
  ASSERT_EQ(q.rays.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    ExpectSameRay(q.rays.Get(i), TestRay(float(i + 1)));
    EXPECT_EQ(q.throughput[i].y, float(i));
    EXPECT_EQ(q.owner[i], uint32_t(10 + i));
    EXPECT_EQ(q.prev_pdf[i], 0.25f * i);
    EXPECT_EQ(q.prev_delta[i], i == 1 ? 1 : 0);
    EXPECT_EQ(q.eta_scale[i], 1.5f + i);
  }
  q.Reset(2);
  q.Close();
  EXPECT_EQ(q.size(), 0u);
  EXPECT_EQ(q.rays.size(), 0u);
}

TEST(WorkQueues, CameraPathsStartFromTheCameraRays) {
  RayBatch camera;
  camera.Resize(5);
  for (int i = 0; i < 5; ++i) camera.Set(i, TestRay(float(i)));
  PathQueue q;
  q.Reset(2);
  q.Push(PathItem{});
  q.StartCamera(camera);
  ASSERT_EQ(q.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    ExpectSameRay(q.rays.Get(i), TestRay(float(i)));
    EXPECT_EQ(q.owner[i], uint32_t(i));
    EXPECT_EQ(q.throughput[i].x, 1.0f);
    EXPECT_EQ(q.prev_delta[i], 1);  // the camera ray: the emission it finds is counted in full
    EXPECT_EQ(q.eta_scale[i], 1.0f);
  }
}

TEST(WorkQueues, SurfaceAndShadowQueuesPushEveryField) {
  SurfaceHitQueue hits;
  hits.Reset(4);
  const SurfacePoint a{Vec3(1, 2, 3), Vec3(0, 0, 1), Vec3(0, 1, 0), Vec2(0.25f, 0.5f), 7};
  hits.Push(3, a);
  hits.Push(1, SurfacePoint{});
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_EQ(hits.slot[0], 3u);
  EXPECT_EQ(hits.slot[1], 1u);
  const SurfacePoint b = hits.Surface(0);
  EXPECT_EQ(b.p.z, 3.0f);
  EXPECT_EQ(b.ng.z, 1.0f);
  EXPECT_EQ(b.ns.y, 1.0f);
  EXPECT_EQ(b.uv.y, 0.5f);
  EXPECT_EQ(b.mesh, 7u);

  ShadowQueue shadow;
  shadow.Reset(3);
  shadow.Push(TestRay(2), 9, Vec3(0.5f));
  shadow.Close();
  ASSERT_EQ(shadow.rays.size(), 1u);
  ExpectSameRay(shadow.rays.Get(0), TestRay(2));
  EXPECT_EQ(shadow.owner[0], 9u);
  EXPECT_EQ(shadow.value[0].z, 0.5f);
}

TEST(SpawnRay, LeavesOnTheSideOfItsDirection) {
  const SurfacePoint s{Vec3(4, -2, 1), Vec3(0, 0, 1), Vec3(0, 0, 1), Vec2(0.0f, 0.0f), 0};
  const float scale = 10.0f;
  const float eps = SecondaryRayEpsilon(s.p, scale);
  EXPECT_EQ(eps, 1e-5f * 4.0f + 1e-6f * scale);
  const Ray up = SpawnRay(s, Normalize(Vec3(1, 0, 1)), scale);
  EXPECT_EQ(up.origin.z, s.p.z + eps);
  EXPECT_EQ(up.origin.x, s.p.x);
  EXPECT_EQ(up.tnear, 0.0f);
  EXPECT_EQ(up.tfar, std::numeric_limits<float>::infinity());
  const Ray down = SpawnRay(s, Vec3(0, 0, -1), scale, 3.0f);
  EXPECT_EQ(down.origin.z, s.p.z - eps);
  EXPECT_EQ(down.tfar, 3.0f);
}

TEST(SpawnRay, ShadowRayAimsAtItsTargetAndStopsShort) {
  const SurfacePoint s{Vec3(0.5f, 0.25f, 0), Vec3(0, 0, 1), Vec3(0, 0, 1), Vec2(0.0f, 0.0f), 0};
  const Vec3 target(2, 1, 3);
  const Vec3 dir = Normalize(target - s.p);
  const Ray r = SpawnRayTo(s, dir, target, 1.0f);
  EXPECT_GT(r.origin.z, 0.0f);
  const Vec3 to_target = target - r.origin;
  const float length = Length(to_target);
  EXPECT_EQ(r.direction.x, (to_target / length).x);
  EXPECT_EQ(r.tfar, ShadowRayEnd(length));
  EXPECT_LT(r.tfar, length);
  EXPECT_GT(r.tfar, length * 0.999f);
  const Vec3 end = r.origin + r.direction * r.tfar;
  EXPECT_LT(Length(target - end), 1e-3f * length);
}

TEST(IntegratorScratch, EachIntegratorMakesItsOwn) {
  PropertyList props;
  const SourceLocation where;
  for (const char* type : {"normals", "ao", "path_mis", "direct_ems", "photonmapper"}) {
    const std::unique_ptr<Integrator> integrator = MakeIntegrator(type, props, where);
    const std::unique_ptr<IntegratorScratch> a = integrator->NewScratch();
    const std::unique_ptr<IntegratorScratch> b = integrator->NewScratch();
    ASSERT_TRUE(a && b) << type;
    EXPECT_NE(a.get(), b.get()) << type;
    EXPECT_EQ(typeid(*a), typeid(*b)) << type;
  }
  const std::unique_ptr<IntegratorScratch> normals = MakeNormalsIntegrator()->NewScratch();
  const std::unique_ptr<IntegratorScratch> ao = MakeAoIntegrator()->NewScratch();
  EXPECT_NE(typeid(*normals), typeid(*ao));
}

}  // namespace
}  // namespace lanes
