// AnalyticShape on its own: Mitsuba 3's definitions of sphere, disk and cylinder, their
// tight world bounds, surface areas, the surface rebuilt from hit parameters, and the
// transforms each refuses.

#include "geometry/analytic_shape.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"

namespace lanes {
namespace {

Transform Make(const Matrix4& m) {
  Transform t;
  EXPECT_TRUE(Transform::FromMatrix(m, &t));
  return t;
}

Vec3 Apply(const AnalyticShape& s, double x, double y, double z) {
  const Matrix4& m = s.to_world.matrix();
  return Vec3(float(m(0, 0) * x + m(0, 1) * y + m(0, 2) * z + m(0, 3)),
              float(m(1, 0) * x + m(1, 1) * y + m(1, 2) * z + m(1, 3)),
              float(m(2, 0) * x + m(2, 1) * y + m(2, 2) * z + m(2, 3)));
}

/// Points over the shape's object-space surface, by the shape's own parameters.
std::vector<Vec3> SurfacePoints(const AnalyticShape& s, int n) {
  std::vector<Vec3> out;
  Pcg32 rng(3, 5);
  for (int i = 0; i < n; ++i) {
    const double phi = 2.0 * M_PI * rng.NextFloat(), w = rng.NextFloat();
    if (s.kind == ShapeKind::kSphere) {
      const double z = 2.0 * w - 1.0, r = std::sqrt(1.0 - z * z);
      out.push_back(Apply(s, r * std::cos(phi), r * std::sin(phi), z));
    } else if (s.kind == ShapeKind::kDisk) {
      out.push_back(Apply(s, std::cos(phi), std::sin(phi), 0.0));  // the rim bounds the disk
    } else {
      out.push_back(Apply(s, std::cos(phi), std::sin(phi), i % 2 ? 0.0 : 1.0));
    }
  }
  return out;
}

void ExpectTightBounds(const AnalyticShape& s) {
  const BBox box = s.Bounds();
  BBox sampled;
  for (const Vec3& p : SurfacePoints(s, 20000)) {
    sampled.Extend(p);
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(box.min[a], p[a]);
      EXPECT_GE(box.max[a], p[a]);
    }
  }
  const float size = Length(box.Extent());
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(box.min[a], sampled.min[a], 1e-3f * size);
    EXPECT_NEAR(box.max[a], sampled.max[a], 1e-3f * size);
  }
}

TEST(AnalyticShapeTest, BoundsAreTightUnderRotationAndScale) {
  const Matrix4 rot = RotateMatrix(37.0, {1, 2, 3}) * RotateMatrix(-70.0, {0, 1, 0});
  ExpectTightBounds(AnalyticShape::Sphere({1, 2, 3}, 0.5f));
  ExpectTightBounds(AnalyticShape::Sphere({0, 0, 0}, 1.0f, Make(TranslateMatrix({1, -2, 0}) * rot * ScaleMatrix(Vec3(2.5f)))));
  ExpectTightBounds(AnalyticShape::Disk(Make(TranslateMatrix({0, 1, 0}) * rot * ScaleMatrix({2.0f, 0.5f, 1.0f}))));
  ExpectTightBounds(AnalyticShape::Cylinder({0, 0, 0}, {1, 2, 0.5f}, 0.3f));
  ExpectTightBounds(AnalyticShape::Cylinder({1, 0, 0}, {1, 0, 3}, 0.7f, Make(rot * ScaleMatrix(Vec3(1.5f)))));
}

TEST(AnalyticShapeTest, SurfaceAreas) {
  EXPECT_NEAR(AnalyticShape::Sphere({1, 2, 3}, 0.5f).SurfaceArea(), 4.0 * M_PI * 0.25, 1e-9);
  EXPECT_NEAR(AnalyticShape::Sphere({0, 0, 0}, 2.0f, Make(ScaleMatrix(Vec3(3.0f)))).SurfaceArea(), 4.0 * M_PI * 36.0, 1e-6);
  // An ellipse of semi-axes 2 and 0.5, rotated.
  EXPECT_NEAR(AnalyticShape::Disk(Make(RotateMatrix(30.0, {1, 1, 0}) * ScaleMatrix({2.0f, 0.5f, 7.0f}))).SurfaceArea(),
              M_PI * 1.0, 1e-9);
  EXPECT_NEAR(AnalyticShape::Cylinder({0, 0, 0}, {0, 3, 4}, 0.5f).SurfaceArea(), 2.0 * M_PI * 0.5 * 5.0, 1e-6);
}

TEST(AnalyticShapeTest, SurfaceFromHitParametersFollowsMitsuba) {
  // Sphere: uv = (phi / 2 pi, theta / pi); the point at theta = 90 degrees, phi = 90 degrees
  // is +y from the centre, normal +y (or -y flipped).
  const AnalyticShape sphere = AnalyticShape::Sphere({1, 2, 3}, 2.0f);
  ShapeSurface s = sphere.SurfaceAt(0.25f, 0.5f);
  EXPECT_NEAR(Length(s.p - Vec3(1, 4, 3)), 0.0f, 1e-5f);
  EXPECT_NEAR(Dot(s.n, Vec3(0, 1, 0)), 1.0f, 1e-6f);
  EXPECT_FLOAT_EQ(s.uv.x, 0.25f);
  EXPECT_FLOAT_EQ(s.uv.y, 0.5f);
  EXPECT_NEAR(sphere.SurfaceAt(0.0f, 0.0f).p.z, 5.0f, 1e-5f);  // theta = 0: the +z pole
  const AnalyticShape flipped = AnalyticShape::Sphere({1, 2, 3}, 2.0f, {}, true);
  EXPECT_NEAR(Dot(flipped.SurfaceAt(0.25f, 0.5f).n, Vec3(0, 1, 0)), -1.0f, 1e-6f);

  // Disk: hit parameters are the object-space point; uv = (r, phi / 2 pi); normal +z.
  const AnalyticShape disk = AnalyticShape::Disk(Make(TranslateMatrix({0, 0, 1}) * ScaleMatrix(Vec3(2.0f))));
  s = disk.SurfaceAt(0.0f, -0.5f);
  EXPECT_NEAR(Length(s.p - Vec3(0, -1, 1)), 0.0f, 1e-6f);
  EXPECT_NEAR(Dot(s.n, Vec3(0, 0, 1)), 1.0f, 1e-6f);
  EXPECT_FLOAT_EQ(s.uv.x, 0.5f);
  EXPECT_FLOAT_EQ(s.uv.y, 0.75f);

  // Cylinder along +z from the origin: uv = (phi / 2 pi, z), normal radial outward.
  const AnalyticShape tube = AnalyticShape::Cylinder({0, 0, 0}, {0, 0, 2}, 0.5f);
  s = tube.SurfaceAt(0.3f, 0.25f);
  EXPECT_NEAR(s.p.z, 0.5f, 1e-6f);
  EXPECT_NEAR(std::hypot(s.p.x, s.p.y), 0.5f, 1e-6f);
  EXPECT_NEAR(Dot(s.n, Normalize(Vec3(s.p.x, s.p.y, 0))), 1.0f, 1e-6f);
  EXPECT_FLOAT_EQ(s.uv.y, 0.25f);
}

TEST(AnalyticShapeTest, RefusesWhatMitsubaRefuses) {
  EXPECT_THROW(AnalyticShape::Sphere({0, 0, 0}, 0.0f), Error);
  EXPECT_THROW(AnalyticShape::Sphere({0, 0, 0}, NAN), Error);
  EXPECT_THROW(AnalyticShape::Sphere({0, 0, 0}, 1.0f, Make(ScaleMatrix({1, 2, 1}))), Error);
  Matrix4 projective;
  projective(3, 0) = 0.5;
  EXPECT_THROW(AnalyticShape::Disk(Make(projective)), Error);
  EXPECT_THROW(AnalyticShape::Cylinder({0, 0, 0}, {0, 0, 0}, 1.0f), Error);
  EXPECT_THROW(AnalyticShape::Cylinder({0, 0, 0}, {0, 0, 1}, 1.0f, Make(ScaleMatrix({1, 3, 1}))), Error);
  // A uniform scale is a sphere still; a scale along the tube's axis keeps it a tube.
  EXPECT_NO_THROW(AnalyticShape::Sphere({0, 0, 0}, 1.0f, Make(ScaleMatrix(Vec3(3)))));
  EXPECT_NO_THROW(AnalyticShape::Cylinder({0, 0, 0}, {0, 0, 1}, 1.0f, Make(ScaleMatrix({2, 2, 5}))));
  try {
    AnalyticShape::Sphere({0, 0, 0}, -1.0f, {}, false, SourceLocation{"scene.xml", 7, 3});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scene.xml:7:3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lanes
