// Camera rays against Nori's formulas.
#include <gtest/gtest.h>

#include <cmath>

#include "render/camera/camera.h"

namespace lanes {
namespace {

void ExpectNear(Vec3 a, Vec3 b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Camera, CentreRayLooksDownPlusZWithClipInterval) {
  PerspectiveCamera cam(200, 100, 90.0f, 0.5f, 100.0f, Transform());
  Ray r = cam.GenerateRay({100, 50});
  ExpectNear(r.origin, Vec3(0, 0, 0), 0);
  ExpectNear(r.direction, Vec3(0, 0, 1), 1e-6f);
  EXPECT_FLOAT_EQ(r.tnear, 0.5f);
  EXPECT_FLOAT_EQ(r.tfar, 100.0f);
}

TEST(Camera, CornerRaysFollowNoriSampleToCamera) {
  // fov 90 => c = cot(45°) = 1; aspect a = 2. Camera-space direction of sample (sx, sy) is
  // ((1 - 2 sx/W)/c, (1 - 2 sy/H)/(a c), 1).
  const int w = 200, h = 100;
  PerspectiveCamera cam(w, h, 90.0f, 1e-4f, 1e4f, Transform());
  for (Vec2 s : {Vec2(0, 0), Vec2(200, 100), Vec2(37.5f, 80.25f), Vec2(150, 10)}) {
    Vec3 expected((1 - 2 * s.x / w), (1 - 2 * s.y / h) / 2.0f, 1.0f);
    const float len = Length(expected);
    Ray r = cam.GenerateRay(s);
    ExpectNear(r.direction, expected / len, 1e-6f);
    // tnear = nearClip / dz for the unit direction.
    EXPECT_NEAR(r.tnear, 1e-4f * len, 1e-9f);
    EXPECT_NEAR(r.tfar, 1e4f * len, 1e-1f);
  }
}

TEST(Camera, ImageLeftLooksAlongLookatLeft) {
  // Camera at the origin looking at -z with y up: lookat's left = cross(up, dir) = (-1, 0, 0)... 
  // cross((0,1,0), (0,0,-1)) = (-1, 0, 0). The image's left column must look towards -x.
  Matrix4 m;
  ASSERT_TRUE(LookAtMatrix({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, &m));
  Transform t;
  ASSERT_TRUE(Transform::FromMatrix(m, &t));
  PerspectiveCamera cam(100, 100, 60.0f, 1e-4f, 1e4f, t);
  Ray left = cam.GenerateRay({0, 50});
  Ray right = cam.GenerateRay({100, 50});
  Ray top = cam.GenerateRay({50, 0});
  EXPECT_LT(left.direction.x, 0);
  EXPECT_GT(right.direction.x, 0);
  EXPECT_GT(top.direction.y, 0);
  EXPECT_LT(left.direction.z, 0);
}

TEST(Camera, TransformMovesOriginAndRotatesDirection) {
  Matrix4 m;
  ASSERT_TRUE(LookAtMatrix({1, 2, 3}, {1, 2, 10}, {0, 1, 0}, &m));
  Transform t;
  ASSERT_TRUE(Transform::FromMatrix(m, &t));
  PerspectiveCamera cam(64, 64, 30.0f, 1e-4f, 1e4f, t);
  Ray r = cam.GenerateRay({32, 32});
  ExpectNear(r.origin, Vec3(1, 2, 3), 1e-6f);
  ExpectNear(r.direction, Vec3(0, 0, 1), 1e-6f);
}

}  // namespace
}  // namespace lanes
