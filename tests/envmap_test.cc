// The envmap emitter: the lat-long convention, its density (normalised, matching the samples'
// histogram, equal to BackgroundPdf), irradiance under a constant map and photon flux.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "core/rng.h"
#include "core/transform.h"
#include "io/image_io.h"
#include "light_test_util.h"
#include "render/lights/emitter.h"
#include "render/lights/lat_long.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::MeanMatches;
using testing::UnitBounds;

/// A small map with a strong, uneven pattern (a bright spot, a black column, coloured pixels).
std::shared_ptr<RgbImage> PatternImage(int w, int h) {
  auto image = std::make_shared<RgbImage>();
  image->width = w;
  image->height = h;
  image->rgb.resize(size_t(w) * h * 3);
  Pcg32 rng(42, 1);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      float* p = &image->rgb[(size_t(r) * w + c) * 3];
      const float base = c == 3 ? 0.0f : 0.1f + rng.NextFloat();
      p[0] = base, p[1] = base * 0.5f, p[2] = base * (c % 2 ? 2.0f : 0.2f);
    }
  float* spot = &image->rgb[(size_t(h / 3) * w + w / 2) * 3];
  spot[0] = spot[1] = spot[2] = 50.0f;
  return image;
}

EmitterDesc EnvDesc(std::shared_ptr<const RgbImage> image, float scale, const Matrix4& to_world) {
  EmitterDesc d;
  d.type = EmitterType::kEnvMap;
  d.image = std::move(image);
  d.scale = scale;
  EXPECT_TRUE(Transform::FromMatrix(to_world, &d.to_world));
  return d;
}

Vec2 Uniform2(Pcg32& rng) { return Vec2(rng.NextFloat(), rng.NextFloat()); }

TEST(LatLong, ConventionAndRoundTrip) {
  auto near = [](Vec3 a, Vec3 b) { return Length(a - b) < 1e-5f; };
  EXPECT_TRUE(near(LatLongToDirection(Vec2(0.5f, 0.0f)), Vec3(0, 1, 0)));   // top row looks up
  EXPECT_TRUE(near(LatLongToDirection(Vec2(0.5f, 0.5f)), Vec3(0, 0, 1)));   // image centre: +z
  EXPECT_TRUE(near(LatLongToDirection(Vec2(0.0f, 0.5f)), Vec3(0, 0, -1)));  // left edge: −z
  EXPECT_TRUE(near(LatLongToDirection(Vec2(0.25f, 0.5f)), Vec3(1, 0, 0)));
  EXPECT_TRUE(near(LatLongToDirection(Vec2(0.75f, 0.5f)), Vec3(-1, 0, 0)));
  Pcg32 rng(1, 2);
  for (int i = 0; i < 10000; ++i) {
    const Vec2 uv = Uniform2(rng);
    const Vec3 d = LatLongToDirection(uv);
    ASSERT_NEAR(Length(d), 1.0f, 1e-5f);
    const Vec2 back = DirectionToLatLong(d);
    ASSERT_GE(back.x, 0.0f);
    ASSERT_LT(back.x, 1.0f);
    // u is meaningless at the poles.
    if (std::sin(kPi * uv.y) > 1e-3f) {
      ASSERT_NEAR(std::fmod(back.x - uv.x + 1.5f, 1.0f) - 0.5f, 0.0f, 1e-4f) << uv.x;
    }
    ASSERT_NEAR(back.y, uv.y, 1e-3f);
    ASSERT_TRUE(near(LatLongToDirection(back), d));
  }
}

TEST(EnvMap, PixelsLandWhereTheConventionSays) {
  // 8×4 black map with one bright pixel per test: the top row is seen looking up (+y), the
  // pixel at u = ¼ on the equator looking along +x; toWorld rotates the map into place.
  auto one_pixel = [](int col, int row) {
    auto image = std::make_shared<RgbImage>(RgbImage{8, 4, std::vector<float>(8 * 4 * 3, 0.0f)});
    image->rgb[(size_t(row) * 8 + col) * 3] = 1.0f;
    return image;
  };
  const LightSet top = LightSet::Build({EnvDesc(one_pixel(0, 0), 3.0f, Matrix4::Identity())}, {}, UnitBounds());
  EXPECT_EQ(top.Background(Normalize(Vec3(0.001f, 1, -0.01f))).x, 3.0f);
  EXPECT_EQ(top.Background(Vec3(0, -1, 0)).x, 0.0f);
  const LightSet east = LightSet::Build({EnvDesc(one_pixel(2, 1), 1.0f, Matrix4::Identity())}, {}, UnitBounds());
  // Column 2 covers u ∈ [¼, ⅜), row 1 θ ∈ [45°, 90°): just above the equator, a little past +x.
  const Vec3 d = LatLongToDirection(Vec2(0.3f, 0.4f));
  EXPECT_GT(d.x, 0.9f);
  EXPECT_EQ(east.Background(d).x, 1.0f);
  // Rotating 90° about +y carries local +x to world −z.
  const LightSet turned =
      LightSet::Build({EnvDesc(one_pixel(2, 1), 1.0f, RotateMatrix(90.0, Vec3(0, 1, 0)))}, {}, UnitBounds());
  EXPECT_EQ(turned.Background(Vec3(d.z, d.y, -d.x)).x, 1.0f);
  EXPECT_EQ(turned.Background(d).x, 0.0f);
}

/// ∫ f(d) dω over the sphere by the midpoint rule in (z, φ), where dω = dz dφ.
template <typename F>
double IntegrateOverSphere(F f, int nz, int nphi) {
  double sum = 0;
  for (int i = 0; i < nz; ++i) {
    const double z = -1.0 + (i + 0.5) * 2.0 / nz, r = std::sqrt(1.0 - z * z);
    for (int j = 0; j < nphi; ++j) {
      const double phi = (j + 0.5) * 2.0 * M_PI / nphi;
      sum += f(Vec3(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z)));
    }
  }
  return sum * (2.0 / nz) * (2.0 * M_PI / nphi);
}

TEST(EnvMap, PdfIntegratesToOneAndRadianceToThePixelSum) {
  const auto image = PatternImage(16, 8);
  const float scale = 0.7f;
  const LightSet lights =
      LightSet::Build({EnvDesc(image, scale, RotateMatrix(40.0, Normalize(Vec3(1, 2, 3))))}, {}, UnitBounds());
  EXPECT_TRUE(lights.HasEnvironment());
  EXPECT_NEAR(IntegrateOverSphere([&](Vec3 d) { return lights.BackgroundPdf(d); }, 1000, 1000), 1.0, 5e-3);
  // Each pixel is the patch θ ∈ [πr/h, π(r+1)/h), φ ∈ [2πc/w, 2π(c+1)/w) of solid angle
  // (2π/w)(cos θ0 − cos θ1).
  double exact = 0;
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < 16; ++c)
      exact += image->rgb[(size_t(r) * 16 + c) * 3] * (2 * M_PI / 16) *
               (std::cos(M_PI * r / 8) - std::cos(M_PI * (r + 1) / 8));
  const double integral = IntegrateOverSphere([&](Vec3 d) { return lights.Background(d).x; }, 1000, 1000);
  EXPECT_NEAR(integral, scale * exact, 5e-3 * scale * exact);
}

TEST(EnvMap, SamplesFollowThePdfAndMatchBackground) {
  const int w = 16, h = 8;
  const auto image = PatternImage(w, h);
  const Matrix4 rotation = RotateMatrix(-25.0, Normalize(Vec3(0.5f, 1, 0)));
  const LightSet lights = LightSet::Build({EnvDesc(image, 2.0f, rotation)}, {}, UnitBounds());
  Transform to_world;
  ASSERT_TRUE(Transform::FromMatrix(rotation, &to_world));
  Transform to_local;
  ASSERT_TRUE(Transform::FromMatrix(to_world.inverse_matrix(), &to_local));

  // Expected pixel probabilities, from the definition: luminance × sin θ at the row centre.
  std::vector<double> expected(size_t(w) * h);
  double total = 0;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const float* p = &image->rgb[(size_t(r) * w + c) * 3];
      total += expected[size_t(r) * w + c] = Luminance(Vec3(p[0], p[1], p[2])) * std::sin(M_PI * (r + 0.5) / h);
    }
  const int n = 200000;
  std::vector<int> counts(expected.size(), 0);
  int mismatches = 0;
  Pcg32 rng(77, 3);
  for (int i = 0; i < n; ++i) {
    const LightSample s = lights.Sample(Vec3(0.0f), rng.NextFloat(), Uniform2(rng));
    ASSERT_EQ(s.distance, std::numeric_limits<float>::infinity());
    ASSERT_FALSE(s.delta);
    if (s.pdf == 0) continue;  // a pole
    ASSERT_NEAR(Length(s.wi), 1.0f, 1e-5f);
    const Vec2 uv = DirectionToLatLong(Normalize(to_local.ApplyVector(s.wi)));
    const int c = std::min(int(uv.x * w), w - 1), r = std::min(int(uv.y * h), h - 1);
    // Sample and BackgroundPdf must agree; near a pole the density is 1 / sin θ with θ tiny,
    // and re-deriving θ from the rotated direction changes it by float rounding, so only
    // directions clear of the poles are compared.
    if (std::sin(kPi * uv.y) > 0.01f) {
      const float pdf = lights.BackgroundPdf(s.wi);
      const Vec3 l = lights.Background(s.wi);
      const bool agree = std::fabs(s.pdf - pdf) <= 1e-3f * pdf &&
                         std::fabs(s.value.x - l.x / s.pdf) <= 1e-3f * s.value.x + 1e-6f &&
                         std::fabs(s.value.z - l.z / s.pdf) <= 1e-3f * s.value.z + 1e-6f;
      if (!agree && ++mismatches > n / 20000 && mismatches < n / 20000 + 5)
        ADD_FAILURE() << "sample pdf " << s.pdf << " value " << s.value.x << " vs BackgroundPdf " << pdf
                      << " Background/pdf " << l.x / s.pdf;
    }
    ++counts[size_t(r) * w + c];
  }
  // A sample within rounding of a pixel edge can look its direction up in the neighbour; that
  // happens a handful of times in a million, a wrong density or value far more often.
  EXPECT_LE(mismatches, n / 20000);
  // Pearson's χ² over the pixels; a black pixel must never be drawn.
  double chi2 = 0;
  int cells = 0;
  for (size_t i = 0; i < expected.size(); ++i) {
    const double e = n * expected[i] / total;
    if (expected[i] == 0) {
      EXPECT_EQ(counts[i], 0) << "pixel " << i;
      continue;
    }
    chi2 += (counts[i] - e) * (counts[i] - e) / e;
    ++cells;
  }
  // The χ² statistic with k − 1 degrees of freedom has mean k − 1 and variance 2(k − 1);
  // 5 standard deviations is far in the tail, and a wrong density gives thousands.
  const double dof = cells - 1;
  EXPECT_LT(chi2, dof + 5 * std::sqrt(2 * dof)) << cells << " cells";
}

TEST(EnvMap, ConstantMapIrradianceIsPiLScale) {
  auto image = std::make_shared<RgbImage>(RgbImage{12, 6, std::vector<float>(12 * 6 * 3, 1.5f)});
  const LightSet lights = LightSet::Build({EnvDesc(image, 2.0f, RotateMatrix(70.0, Vec3(1, 0, 0)))}, {}, UnitBounds());
  Pcg32 rng(4, 4);
  for (Vec3 n : {Vec3(0, 1, 0), Normalize(Vec3(1, -1, 2))}) {
    RunningStats e;
    for (int i = 0; i < 50000; ++i) {
      const LightSample s = lights.Sample(Vec3(0.0f), rng.NextFloat(), Uniform2(rng));
      e.Add(s.value.y * std::max(0.0f, Dot(n, s.wi)));
    }
    EXPECT_TRUE(MeanMatches(e, M_PI * 1.5 * 2.0));
  }
}

TEST(EnvMap, PhotonFluxIsPiRSquaredTimesIntegratedRadiance) {
  const int w = 16, h = 8;
  const auto image = PatternImage(w, h);
  BBox bounds;
  bounds.Extend(Vec3(0, 0, 0));
  bounds.Extend(Vec3(2, 2, 1));
  const float radius = 1.5f;
  const LightSet lights = LightSet::Build({EnvDesc(image, 1.0f, RotateMatrix(10.0, Vec3(0, 0, 1)))}, {}, bounds);
  double exact_blue = 0;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      exact_blue += image->rgb[(size_t(r) * w + c) * 3 + 2] * (2 * M_PI / w) *
                    (std::cos(M_PI * r / h) - std::cos(M_PI * (r + 1) / h));
  Pcg32 rng(6, 6);
  RunningStats blue;
  for (int i = 0; i < 100000; ++i) {
    const PhotonSample p = lights.SamplePhoton(rng.NextFloat(), Uniform2(rng), Uniform2(rng));
    blue.Add(p.power.z);
    const Vec3 to_center = Vec3(1, 1, 0.5f) - p.origin;
    ASSERT_GT(Dot(to_center, p.direction), 0.0f);
    ASSERT_LE(Length(to_center - p.direction * Dot(to_center, p.direction)), radius * (1 + 1e-5f));
  }
  EXPECT_TRUE(MeanMatches(blue, M_PI * radius * radius * exact_blue));
}

TEST(EnvMap, BlackMapStillHasANormalisedDensity) {
  auto image = std::make_shared<RgbImage>(RgbImage{4, 2, std::vector<float>(4 * 2 * 3, 0.0f)});
  const LightSet lights = LightSet::Build({EnvDesc(image, 1.0f, Matrix4::Identity())}, {}, UnitBounds());
  EXPECT_NEAR(IntegrateOverSphere([&](Vec3 d) { return lights.BackgroundPdf(d); }, 400, 400), 1.0, 5e-3);
  const LightSample s = lights.Sample(Vec3(0.0f), 0.5f, Vec2(0.3f, 0.3f));
  EXPECT_EQ(s.value, Vec3(0.0f));
}

}  // namespace
}  // namespace lanes
