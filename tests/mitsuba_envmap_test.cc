// Mitsuba 3's envmap (bilinear): its orientation at hand-picked directions (pixel centres along
// a row, the poles as the first and last rows), to_world and scale, Sample against Background
// and BackgroundPdf, the density's integral and a χ² test of the samples against it, the
// irradiance of a constant map, and MIS compensation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "core/rng.h"
#include "core/transform.h"
#include "harness/chi2.h"
#include "io/image_io.h"
#include "light_test_util.h"
#include "render/lights/emitter.h"
#include "render/lights/lat_long.h"

namespace lanes {
namespace {

using testing::MeanMatches;
using testing::UnitBounds;

Vec2 Uniform2(Pcg32& rng) { return Vec2(rng.NextFloat(), rng.NextFloat()); }

EmitterDesc MitsubaEnv(std::shared_ptr<const RgbImage> image, float scale, const Matrix4& to_world,
                       bool mis_compensation = false) {
  EmitterDesc d;
  d.type = EmitterType::kMitsubaEnvMap;
  d.image = std::move(image);
  d.scale = scale;
  d.mis_compensation = mis_compensation;
  EXPECT_TRUE(Transform::FromMatrix(to_world, &d.to_world));
  return d;
}

std::shared_ptr<RgbImage> Black(int w, int h) {
  return std::make_shared<RgbImage>(RgbImage{w, h, std::vector<float>(size_t(w) * h * 3, 0.0f)});
}

void SetPixel(RgbImage* image, int col, int row, Vec3 c) {
  float* p = &image->rgb[(size_t(row) * image->width + col) * 3];
  p[0] = c.x, p[1] = c.y, p[2] = c.z;
}

/// The direction of spherical angles θ from +y and φ = atan2(x, −z), Mitsuba's convention.
Vec3 Spherical(double theta_deg, double phi_deg) {
  const double t = theta_deg * M_PI / 180, p = phi_deg * M_PI / 180;
  return Vec3(float(std::sin(p) * std::sin(t)), float(std::cos(t)), float(-std::cos(p) * std::sin(t)));
}

std::shared_ptr<RgbImage> PatternImage(int w, int h) {
  auto image = Black(w, h);
  Pcg32 rng(42, 1);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const float base = c == 3 ? 0.0f : 0.1f + rng.NextFloat();
      SetPixel(image.get(), c, r, Vec3(base, base * 0.5f, base * (c % 2 ? 2.0f : 0.2f)));
    }
  SetPixel(image.get(), w / 2, h / 3, Vec3(50.0f));
  return image;
}

TEST(MitsubaEnvMap, PixelsSitWhereMitsubasConventionPutsThem) {
  // 8 × 5: column c is seen at φ = 360° (c + ½) / 8, row r at θ = 180° r / 4, so row 2 is
  // the horizon and rows 0 and 4 the poles.
  auto image = Black(8, 5);
  SetPixel(image.get(), 1, 2, Vec3(4, 2, 1));  // φ = 67.5°, θ = 90°
  SetPixel(image.get(), 6, 1, Vec3(3.0f));     // φ = 292.5°, θ = 45°
  for (int c = 0; c < 8; ++c) SetPixel(image.get(), c, 0, Vec3(5.0f));  // the sky's pole
  const LightSet lights = LightSet::Build({MitsubaEnv(image, 2.0f, Matrix4::Identity())}, {}, UnitBounds());
  auto near = [](Vec3 a, Vec3 b) { return Length(a - b) <= 1e-4f * (1 + Length(b)); };
  EXPECT_TRUE(near(lights.Background(Spherical(90, 67.5)), Vec3(8, 4, 2)));
  EXPECT_TRUE(near(lights.Background(Spherical(45, 292.5)), Vec3(6.0f)));
  EXPECT_TRUE(near(lights.Background(Vec3(0, 1, 0)), Vec3(10.0f)));  // straight up: row 0
  EXPECT_TRUE(near(lights.Background(Vec3(0, -1, 0)), Vec3(0.0f)));
  // Half-way between two grid points in φ and in θ: the bilinear blend.
  EXPECT_TRUE(near(lights.Background(Spherical(90, 45)), Vec3(4, 2, 1)));       // half of column 1
  EXPECT_TRUE(near(lights.Background(Spherical(67.5, 67.5)), Vec3(4, 2, 1)));   // half of row 2
  EXPECT_TRUE(near(lights.Background(Spherical(22.5, 292.5)), Vec3(8.0f)));     // rows 0 and 1
  // +z (φ = 180°) is the image's centre, between columns 3 and 4; −z (φ = 0) is the seam
  // between the last column and the first.
  auto seam = Black(8, 5);
  SetPixel(seam.get(), 7, 2, Vec3(2.0f));
  SetPixel(seam.get(), 4, 2, Vec3(6.0f));
  const LightSet wrap = LightSet::Build({MitsubaEnv(seam, 1.0f, Matrix4::Identity())}, {}, UnitBounds());
  EXPECT_TRUE(near(wrap.Background(Vec3(0, 0, -1)), Vec3(1.0f)));
  EXPECT_TRUE(near(wrap.Background(Vec3(0, 0, 1)), Vec3(3.0f)));
  // to_world turns the map: a 90° turn about +y takes local +x (φ = 90°) to world −z.
  auto east = Black(8, 5);
  SetPixel(east.get(), 1, 2, Vec3(1.0f));
  SetPixel(east.get(), 2, 2, Vec3(1.0f));
  const LightSet turned = LightSet::Build({MitsubaEnv(east, 1.0f, RotateMatrix(90.0, Vec3(0, 1, 0)))}, {}, UnitBounds());
  EXPECT_TRUE(near(turned.Background(Vec3(0, 0, -1)), Vec3(1.0f)));
  EXPECT_TRUE(near(turned.Background(Vec3(1, 0, 0)), Vec3(0.0f)));
}

TEST(MitsubaEnvMap, DensityIntegratesToOneAndSamplesAgreeWithBackground) {
  const auto image = PatternImage(16, 9);
  const Matrix4 rotation = RotateMatrix(-25.0, Normalize(Vec3(0.5f, 1, 0)));
  for (bool mis : {false, true}) {
    const LightSet lights = LightSet::Build({MitsubaEnv(image, 2.0f, rotation, mis)}, {}, UnitBounds());
    // ∫ pdf dω over (cos θ, φ), on which dω = dcos θ dφ.
    double integral = 0;
    const int nc = 600, np = 1200;
    for (int i = 0; i < nc; ++i)
      for (int j = 0; j < np; ++j) {
        const double c = -1 + 2 * (i + 0.5) / nc, phi = 2 * M_PI * (j + 0.5) / np;
        integral += lights.BackgroundPdf(CosThetaPhiToDirection(c, phi)) * (2.0 / nc) * (2 * M_PI / np);
      }
    EXPECT_NEAR(integral, 1.0, 3e-3) << mis;
    Pcg32 rng(77, 3);
    int mismatches = 0;
    for (int i = 0; i < 20000; ++i) {
      const LightSample s = lights.Sample(Vec3(0.0f), rng.NextFloat(), Uniform2(rng));
      ASSERT_TRUE(std::isinf(s.distance));
      if (s.pdf == 0) continue;
      const float pdf = lights.BackgroundPdf(s.wi);
      const Vec3 l = lights.Background(s.wi);
      if (!(std::fabs(pdf - s.pdf) <= 1e-3f * s.pdf && std::fabs(l.x / s.pdf - s.value.x) <= 1e-3f * s.value.x + 1e-6f))
        ++mismatches;
    }
    // Rounding near the poles, where the density divides by sin θ, may disagree rarely.
    EXPECT_LE(mismatches, 2) << mis;
  }
}

TEST(MitsubaEnvMap, SamplesFollowTheDensityChi2) {
  const auto image = PatternImage(12, 7);
  const LightSet lights =
      LightSet::Build({MitsubaEnv(image, 1.0f, RotateMatrix(40.0, Normalize(Vec3(1, 2, 3))))}, {}, UnitBounds());
  Chi2Table table(20, 40, -1, 1, 0, 2 * M_PI);
  const uint64_t n = 400000;
  Pcg32 rng(5, 5);
  for (uint64_t i = 0; i < n; ++i) {
    const LightSample s = lights.Sample(Vec3(0.0f), rng.NextFloat(), Uniform2(rng));
    if (s.pdf == 0) continue;
    const Vec2 cp = DirectionToCosThetaPhi(s.wi);
    table.Add(cp.x, cp.y);
  }
  table.IntegrateExpected([&](double c, double phi) { return lights.BackgroundPdf(CosThetaPhiToDirection(c, phi)); },
                          double(n));
  const Chi2Result r = table.Test(double(n), 5, 0.01);
  EXPECT_TRUE(r.passed) << r.Summary();
}

TEST(MitsubaEnvMap, ConstantMapIrradianceIsPiLScaleAndPhotonsCarryItsFlux) {
  auto image = std::make_shared<RgbImage>(RgbImage{12, 6, std::vector<float>(12 * 6 * 3, 1.5f)});
  BBox bounds;
  bounds.Extend(Vec3(0, 0, 0));
  bounds.Extend(Vec3(2, 1, 2));
  const LightSet lights = LightSet::Build({MitsubaEnv(image, 2.0f, RotateMatrix(70.0, Vec3(1, 0, 0)))}, {}, bounds);
  EXPECT_NEAR(lights.Background(Normalize(Vec3(0.3f, -0.2f, 1))).x, 3.0f, 1e-5f);
  Pcg32 rng(4, 4);
  for (Vec3 n : {Vec3(0, 1, 0), Normalize(Vec3(1, -1, 2))}) {
    RunningStats e;
    for (int i = 0; i < 50000; ++i) {
      const LightSample s = lights.Sample(Vec3(0.0f), rng.NextFloat(), Uniform2(rng));
      e.Add(s.value.y * std::max(0.0f, Dot(n, s.wi)));
    }
    EXPECT_TRUE(MeanMatches(e, M_PI * 1.5 * 2.0));
  }
  // Φ = πR² ∫ L dω = πR² · 4π L.
  const double radius = 0.5 * Length(bounds.Extent());
  RunningStats flux;
  for (int i = 0; i < 50000; ++i) flux.Add(lights.SamplePhoton(rng.NextFloat(), Uniform2(rng), Uniform2(rng)).power.x);
  EXPECT_TRUE(MeanMatches(flux, M_PI * radius * radius * 4 * M_PI * 3.0));
}

TEST(MitsubaEnvMap, MisCompensationLeavesBelowMeanPixelsUnsampled) {
  // Half the map at 1, half at 3: the mean 2 is subtracted, so only the bright half is drawn.
  auto image = std::make_shared<RgbImage>(RgbImage{8, 5, std::vector<float>(8 * 5 * 3, 1.0f)});
  for (int r = 0; r < 5; ++r)
    for (int c = 4; c < 8; ++c) SetPixel(image.get(), c, r, Vec3(3.0f));
  const LightSet lights = LightSet::Build({MitsubaEnv(image, 1.0f, Matrix4::Identity(), true)}, {}, UnitBounds());
  EXPECT_EQ(lights.BackgroundPdf(Spherical(90, 90)), 0.0f);  // column 1 of the dim half
  EXPECT_GT(lights.BackgroundPdf(Spherical(90, 250)), 0.0f);
  // The radiance itself is unchanged.
  EXPECT_NEAR(lights.Background(Spherical(90, 90)).x, 1.0f, 1e-5f);
}

}  // namespace
}  // namespace lanes
