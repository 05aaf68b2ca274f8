// Mitsuba 3's cameras (CameraDesc, Camera) against independent references: rays projected
// back into the image, fields of view measured between edge rays, the orthographic extent,
// thinlens rays through the focus plane, and Nori's camera left bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "core/error.h"
#include "render/camera/camera_model.h"
#include "test_util.h"

namespace lanes {
namespace {

constexpr double kPiD = 3.14159265358979323846;

Transform LookAt(Vec3 origin, Vec3 target, Vec3 up) {
  Matrix4 m;
  EXPECT_TRUE(LookAtMatrix(origin, target, up, &m));
  Transform t;
  EXPECT_TRUE(Transform::FromMatrix(m, &t));
  return t;
}

/// Degrees between two unit directions, in double.
double AngleDegrees(Vec3 a, Vec3 b) {
  const double d = double(a.x) * b.x + double(a.y) * b.y + double(a.z) * b.z;
  return std::acos(std::clamp(d, -1.0, 1.0)) * 180.0 / kPiD;
}

/// The camera-space point of world point p (inverting the lookat frame by hand: its columns
/// are orthonormal, so the inverse is the transpose).
Vec3 ToCamera(const Transform& t, Vec3 p) {
  const Matrix4& m = t.matrix();
  const double q[3] = {p.x - m(0, 3), p.y - m(1, 3), p.z - m(2, 3)};
  double c[3];
  for (int k = 0; k < 3; ++k) c[k] = m(0, k) * q[0] + m(1, k) * q[1] + m(2, k) * q[2];
  return Vec3(float(c[0]), float(c[1]), float(c[2]));
}

TEST(CameraModel, PerspectiveRaysProjectBackToTheirPixel) {
  // Mitsuba's projection run forwards: camera point (x, y, z) lands at film fraction
  // u = (1 − x/(z·t))/2 − px, v = (1 − y·a/(z·t))/2 − py, t = tan(fov/2), a = W/H.
  CameraDesc d;
  d.width = 320;
  d.height = 200;
  d.fov = 50.0f;
  d.principal_point_offset_x = 0.1f;
  d.principal_point_offset_y = -0.05f;
  d.to_world = LookAt({1, 2, 3}, {-2, 0.5f, 7}, {0, 1, 0.2f});
  const Camera cam = Camera::FromDesc(d);
  const double t = std::tan(25.0 * kPiD / 180.0), a = 320.0 / 200.0;
  std::mt19937 gen(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 200; ++i) {
    const Vec2 s(u(gen) * 320, u(gen) * 200);
    const Ray r = cam.GenerateRay(s);
    EXPECT_NEAR(Length(r.direction), 1.0f, 1e-6f);
    const Vec3 p = ToCamera(d.to_world, r.origin + r.direction * 5.0f);
    const double fu = (1 - p.x / (p.z * t)) / 2 - 0.1, fv = (1 - p.y * a / (p.z * t)) / 2 + 0.05;
    EXPECT_NEAR(fu * 320, s.x, 2e-3) << i;
    EXPECT_NEAR(fv * 200, s.y, 2e-3) << i;
    // The clip interval is the near and far planes: camera z of the ends.
    EXPECT_NEAR(ToCamera(d.to_world, r.origin + r.direction * r.tnear).z, 1e-2, 1e-6);
    EXPECT_NEAR(ToCamera(d.to_world, r.origin + r.direction * r.tfar).z / 1e4, 1.0, 1e-5);
  }
}

TEST(CameraModel, PrincipalPointOffsetMovesTheOpticalAxisAcrossTheImage) {
  // The ray along camera +z comes from film fraction 0.5 − offset.
  CameraDesc d;
  d.width = 100;
  d.height = 80;
  d.fov = 40.0f;
  d.principal_point_offset_x = 0.25f;
  d.principal_point_offset_y = -0.125f;
  const Ray r = Camera::FromDesc(d).GenerateRay(Vec2(0.25f * 100, 0.625f * 80));
  EXPECT_NEAR(r.direction.x, 0.0f, 1e-6f);
  EXPECT_NEAR(r.direction.y, 0.0f, 1e-6f);
  EXPECT_NEAR(r.direction.z, 1.0f, 1e-6f);
}

/// The field of view between the rays through two film positions.
double FovBetween(const Camera& cam, Vec2 a, Vec2 b) {
  return AngleDegrees(cam.GenerateRay(a).direction, cam.GenerateRay(b).direction);
}

TEST(CameraModel, FovAxisMeasuresTheFieldOfViewAlongItsAxis) {
  for (const auto& [w, h] : {std::pair{300, 150}, std::pair{120, 240}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    const float fw = float(w), fh = float(h);
    const Vec2 left(0, fh / 2), right(fw, fh / 2), top(fw / 2, 0), bottom(fw / 2, fh), corner0(0, 0), corner1(fw, fh);
    for (FovAxis axis : {FovAxis::kX, FovAxis::kY, FovAxis::kDiagonal, FovAxis::kSmaller, FovAxis::kLarger}) {
      CameraDesc d;
      d.width = w;
      d.height = h;
      d.fov = 37.0f;
      d.fov_axis = axis;
      const Camera cam = Camera::FromDesc(d);
      double measured;
      if (axis == FovAxis::kX || (axis == FovAxis::kLarger && w > h) || (axis == FovAxis::kSmaller && w < h))
        measured = FovBetween(cam, left, right);
      else if (axis == FovAxis::kDiagonal)
        measured = FovBetween(cam, corner0, corner1);
      else
        measured = FovBetween(cam, top, bottom);
      EXPECT_NEAR(measured, 37.0, 1e-3) << int(axis);
    }
  }
}

TEST(CameraModel, FocalLengthIsA35mmDiagonal) {
  // 50 mm on a 36 x 24 mm frame: the diagonal of 43.27 mm subtends 2·atan(21.63/50).
  EXPECT_NEAR(FocalLengthDiagonalFovDegrees(50), 2 * std::atan(std::hypot(36.0, 24.0) / 100) * 180 / kPiD, 1e-9);
  CameraDesc d;
  d.width = 300;
  d.height = 200;
  d.focal_length_mm = 28;
  EXPECT_NEAR(FovBetween(Camera::FromDesc(d), Vec2(0, 0), Vec2(300, 200)), FocalLengthDiagonalFovDegrees(28), 1e-3);
}

TEST(CameraModel, MitsubaPerspectiveIsNorisCameraBitForBit) {
  // Same lookat, same horizontal fov: the two conventions agree, ray for ray.
  const Transform t = LookAt({0, 1, 5}, {0, 0.5f, 0}, {0, 1, 0});
  CameraDesc d;
  d.width = 64;
  d.height = 48;
  d.fov = 45.0f;
  d.near_clip = 1e-4f;
  d.to_world = t;
  const Camera mitsuba = Camera::FromDesc(d);
  const PerspectiveCamera nori(64, 48, 45.0f, 1e-4f, 1e4f, t);
  for (const Vec2 s : {Vec2(0, 0), Vec2(13.25f, 40.5f), Vec2(64, 48)}) {
    const Ray a = mitsuba.GenerateRay(s), b = nori.GenerateRay(s);
    EXPECT_EQ(std::memcmp(&a, &b, sizeof(Ray)), 0);
  }
  // lookat's up is the image's top, and the image's left edge looks to lookat's left
  // (cross(up, forward) = −x here: the camera looks down −z).
  EXPECT_GT(mitsuba.GenerateRay(Vec2(32, 0)).direction.y, mitsuba.GenerateRay(Vec2(32, 48)).direction.y);
  EXPECT_LT(mitsuba.GenerateRay(Vec2(0, 24)).direction.x, 0.0f);
  EXPECT_GT(mitsuba.GenerateRay(Vec2(64, 24)).direction.x, 0.0f);
}

TEST(CameraModel, OrthographicExtentIsTheScaledUnitSquare) {
  // to_world = lookat · scale(3, 2, 1): the image spans camera x in [−3, 3] and y in
  // [−2·H/W, 2·H/W], every ray along the view direction from the near plane.
  const Transform look = LookAt({0, 0, 10}, {0, 0, 0}, {0, 1, 0});
  Transform scaled;
  ASSERT_TRUE(Transform::FromMatrix(look.matrix() * ScaleMatrix({3, 2, 1}), &scaled));
  CameraDesc d;
  d.kind = CameraKind::kOrthographic;
  d.width = 200;
  d.height = 100;
  d.near_clip = 0.5f;
  d.far_clip = 50.0f;
  d.to_world = scaled;
  const Camera cam = Camera::FromDesc(d);
  const Ray left = cam.GenerateRay(Vec2(0, 50)), right = cam.GenerateRay(Vec2(200, 50));
  const Ray top = cam.GenerateRay(Vec2(100, 0)), bottom = cam.GenerateRay(Vec2(100, 100));
  // Camera +x is lookat's left, world −x here; world y is up.
  EXPECT_NEAR(left.origin.x, -3.0f, 1e-5f);
  EXPECT_NEAR(right.origin.x, 3.0f, 1e-5f);
  EXPECT_NEAR(top.origin.y, 1.0f, 1e-5f);
  EXPECT_NEAR(bottom.origin.y, -1.0f, 1e-5f);
  for (const Ray& r : {left, right, top, bottom}) {
    EXPECT_NEAR(r.origin.z, 9.5f, 1e-5f);  // on the near plane
    EXPECT_NEAR(r.direction.z, -1.0f, 1e-6f);
    EXPECT_EQ(r.tnear, 0.0f);
    EXPECT_FLOAT_EQ(r.tfar, 49.5f);
  }
  // The batch path gives the same rays.
  RayBatch rays;
  rays.Resize(2);
  const Vec2 samples[] = {Vec2(0, 50), Vec2(100, 0)};
  cam.GenerateRays(samples, {}, &rays);
  EXPECT_EQ(rays.Get(0).origin.x, left.origin.x);
  EXPECT_EQ(rays.Get(1).origin.y, top.origin.y);
}

TEST(CameraModel, ThinLensRaysMeetThePinholeRayOnTheFocusPlane) {
  const Transform t = LookAt({1, -2, 4}, {0, 0, 0}, {0, 0, 1});
  CameraDesc d;
  d.kind = CameraKind::kThinLens;
  d.width = 160;
  d.height = 90;
  d.fov = 60.0f;
  d.fov_axis = FovAxis::kY;
  d.aperture_radius = 0.2f;
  d.focus_distance = 3.5f;
  d.to_world = t;
  const Camera lens = Camera::FromDesc(d);
  d.kind = CameraKind::kPerspective;
  d.aperture_radius = 0;
  const Camera pinhole = Camera::FromDesc(d);
  ASSERT_TRUE(lens.needs_lens_samples());
  std::mt19937 gen(9);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  double mean_x = 0, mean_y = 0, max_r = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const Vec2 s(u(gen) * 160, u(gen) * 90), l(u(gen), u(gen));
    const Ray p = pinhole.GenerateRay(s), r = lens.GenerateRay(s, l);
    // The pinhole ray's point on the plane z = 3.5 (camera space).
    const Vec3 pc = ToCamera(t, p.origin), pd = ToCamera(t, p.origin + p.direction) - pc;
    const Vec3 focus = pc + pd * ((3.5f - pc.z) / pd.z);
    const Vec3 rc = ToCamera(t, r.origin), rd = ToCamera(t, r.origin + r.direction) - rc;
    const Vec3 hit = rc + rd * ((3.5f - rc.z) / rd.z);
    ASSERT_NEAR(hit.x, focus.x, 2e-5f) << i;
    ASSERT_NEAR(hit.y, focus.y, 2e-5f) << i;
    // Origins on the aperture disk, clip distances along camera z.
    ASSERT_NEAR(rc.z, 0.0f, 1e-5f);
    max_r = std::max(max_r, std::hypot(double(rc.x), double(rc.y)));
    mean_x += rc.x;
    mean_y += rc.y;
    ASSERT_NEAR(ToCamera(t, r.origin + r.direction * r.tnear).z, 1e-2f, 1e-5f);
  }
  EXPECT_LE(max_r, 0.2 + 1e-6);
  EXPECT_GT(max_r, 0.19);
  // The uniform disk's mean is its centre (σ of the mean: 0.2/(2·√n) ≈ 0.0016).
  EXPECT_NEAR(mean_x / n, 0.0, 0.008);
  EXPECT_NEAR(mean_y / n, 0.0, 0.008);
}

TEST(CameraModel, ConcentricDiskIsUniformOnTheDisk) {
  // Equal areas get equal counts: the rings r < √½ and r ≥ √½, and the four quadrants.
  int inner = 0, quadrant[4] = {0, 0, 0, 0};
  const int n = 40000;
  std::mt19937 gen(1);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < n; ++i) {
    const Vec2 p = SquareToConcentricDisk(Vec2(u(gen), u(gen)));
    const float r2 = p.x * p.x + p.y * p.y;
    ASSERT_LE(r2, 1.0f + 1e-6f);
    inner += r2 < 0.5f;
    ++quadrant[(p.x < 0) + 2 * (p.y < 0)];
  }
  // 4σ of a binomial count: 4·√(n·p·(1 − p)).
  EXPECT_NEAR(inner, n / 2, 4 * std::sqrt(n * 0.25));
  for (int q : quadrant) EXPECT_NEAR(q, n / 4, 4 * std::sqrt(n * 0.1875));
  const Vec2 centre = SquareToConcentricDisk(Vec2(0.5f, 0.5f));
  EXPECT_EQ(centre.x, 0.0f);
  EXPECT_EQ(centre.y, 0.0f);
}

TEST(CameraModel, BadDescriptionsAreErrors) {
  const auto expect_error = [](CameraDesc d, const char* phrase) {
    EXPECT_NE(testing::ErrorMessage([&] { Camera::FromDesc(d); }).find(phrase), std::string::npos) << phrase;
  };
  CameraDesc d;
  d.fov = 180.0f;
  expect_error(d, "fov");
  d = CameraDesc();
  d.near_clip = 5;
  d.far_clip = 1;
  expect_error(d, "near_clip");
  d = CameraDesc();
  d.kind = CameraKind::kThinLens;
  expect_error(d, "aperture_radius");
  d = CameraDesc();
  ASSERT_TRUE(Transform::FromMatrix(ScaleMatrix({2, 2, 2}), &d.to_world));
  expect_error(d, "scale");
  d = CameraDesc();
  d.kind = CameraKind::kOrthographic;
  d.principal_point_offset_x = 0.1f;
  expect_error(d, "principal point");
}

}  // namespace
}  // namespace lanes
