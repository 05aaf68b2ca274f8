// Mitsuba 3's emitters in lanes' LightSet: spot (on-axis I/d², the falloff at hand-picked
// angles, the projected texture, photon flux against the closed form), directional (E·cos θ,
// photon flux E·πR²), the textured area light (against hand-computed and numerically
// integrated values) and the bilinear envmap (orientation at hand-picked directions, its
// density against the samples by χ², Sample against Background and BackgroundPdf).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "core/piecewise_bilinear_2d.h"
#include "core/rng.h"
#include "core/transform.h"
#include "harness/chi2.h"
#include "io/image_io.h"
#include "light_test_util.h"
#include "render/lights/emitter.h"
#include "render/lights/lat_long.h"
#include "render/materials/texture.h"

namespace lanes {
namespace {

using testing::MeanMatches;
using testing::UnitBounds;

Vec2 Uniform2(Pcg32& rng) { return Vec2(rng.NextFloat(), rng.NextFloat()); }

Transform FromMatrix(const Matrix4& m) {
  Transform t;
  EXPECT_TRUE(Transform::FromMatrix(m, &t));
  return t;
}

EmitterDesc SpotDesc(Vec3 intensity, float cutoff, float beam, const Matrix4& to_world,
                     std::shared_ptr<const Texture> texture = nullptr) {
  EmitterDesc d;
  d.type = EmitterType::kSpot;
  d.radiance = intensity;
  d.cutoff_angle = cutoff;
  d.beam_width = beam;
  d.to_world = FromMatrix(to_world);
  d.texture = std::move(texture);
  return d;
}

std::shared_ptr<const Texture> TwoByTwoTexture() {
  RgbImage image{2, 2, {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0}};
  return std::make_shared<Texture>(std::move(image));
}

TEST(SpotLight, OnAxisIrradianceIsIntensityOverDistanceSquared) {
  const Vec3 origin(1, 2, 3);
  Matrix4 look;
  ASSERT_TRUE(LookAtMatrix(origin, Vec3(1, 2, -5), Vec3(0, 1, 0), &look));
  const LightSet lights = LightSet::Build({SpotDesc(Vec3(4, 2, 1), 20, 15, look)}, {}, UnitBounds());
  for (float d : {0.5f, 2.0f, 7.0f}) {
    const LightSample s = lights.Sample(origin - Vec3(0, 0, d), 0.3f, Vec2(0.2f, 0.7f));
    EXPECT_TRUE(s.delta);
    EXPECT_EQ(s.pdf, 0.0f);
    EXPECT_NEAR(s.distance, d, 1e-5f * d);
    EXPECT_NEAR(Length(s.wi - Vec3(0, 0, 1)), 0.0f, 1e-6f);
    EXPECT_NEAR(s.value.x, 4.0f / (d * d), 1e-5f * 4.0f / (d * d));
    EXPECT_NEAR(s.value.z, 1.0f / (d * d), 1e-5f / (d * d));
  }
  // Behind the light, nothing.
  EXPECT_EQ(lights.Sample(origin + Vec3(0, 0, 1), 0.0f, Vec2(0.5f, 0.5f)).value, Vec3(0.0f));
}

TEST(SpotLight, FalloffIsLinearInAngleBetweenBeamWidthAndCutoff) {
  // cutoff 30°, beam 20°: full out to 20°, then (30° − θ) / 10°, nothing from 30° on.
  const Matrix4 to_world = RotateMatrix(35.0, Normalize(Vec3(1, 1, 0)));
  const Transform t = FromMatrix(to_world);
  const LightSet lights = LightSet::Build({SpotDesc(Vec3(2.0f), 30, 20, to_world)}, {}, UnitBounds());
  const struct {
    double theta, falloff;
  } cases[] = {{0, 1}, {10, 1}, {19.9, 1}, {21, 0.9}, {25, 0.5}, {29, 0.1}, {30.5, 0}, {60, 0}, {120, 0}};
  for (const auto& c : cases) {
    const double th = c.theta * M_PI / 180, phi = 0.7;
    const Vec3 local(float(std::sin(th) * std::cos(phi)), float(std::sin(th) * std::sin(phi)), float(std::cos(th)));
    const float dist = 3.0f;
    const Vec3 x = t.ApplyVector(local) * dist;  // the light sits at the origin
    const LightSample s = lights.Sample(x, 0.0f, Vec2(0.5f, 0.5f));
    const double expected = 2.0 * c.falloff / (dist * dist);
    EXPECT_NEAR(s.value.y, expected, 2e-4 * 2.0 / (dist * dist)) << "theta " << c.theta;
  }
}

TEST(SpotLight, DefaultBeamWidthIsThreeQuartersOfTheCutoff) {
  // Checked where the loader sets it; here the light with that beam: at 16° (past 15°) the
  // falloff is (20 − 16) / 5.
  const LightSet lights = LightSet::Build({SpotDesc(Vec3(1.0f), 20, 15, Matrix4::Identity())}, {}, UnitBounds());
  const double th = 16 * M_PI / 180;
  const LightSample s = lights.Sample(Vec3(float(std::sin(th)), 0, float(std::cos(th))), 0.0f, Vec2(0.5f, 0.5f));
  EXPECT_NEAR(s.value.x, 0.8, 1e-4);
}

TEST(SpotLight, TextureIsProjectedThroughTheCone) {
  const auto texture = TwoByTwoTexture();
  const float cutoff = 40;
  const LightSet lights = LightSet::Build({SpotDesc(Vec3(3.0f), cutoff, cutoff, Matrix4::Identity(), texture)}, {},
                                          UnitBounds());
  // Mitsuba's projection: uv = ½ + ½ (x, y) / (z tan cutoff), v = 0 at the image's top row,
  // so at the texel centres (¼ or ¾) the texel itself, hand-read from TwoByTwoTexture.
  const float tan_c = std::tan(cutoff * float(M_PI) / 180);
  const struct {
    Vec2 uv;
    Vec3 texel;
  } cases[] = {{{0.25f, 0.25f}, {1, 0, 0}}, {{0.75f, 0.25f}, {0, 1, 0}}, {{0.25f, 0.75f}, {0, 0, 1}},
               {{0.75f, 0.75f}, {1, 1, 0}}, {{0.5f, 0.5f}, {0.5f, 0.5f, 0.25f}}};
  for (const auto& c : cases) {
    const Vec3 local = Normalize(Vec3((2 * c.uv.x - 1) * tan_c, (2 * c.uv.y - 1) * tan_c, 1.0f));
    ASSERT_GT(local.z, std::cos(cutoff * float(M_PI) / 180));  // inside the cone
    const LightSample s = lights.Sample(local * 2.0f, 0.0f, Vec2(0.5f, 0.5f));
    const Vec3 expected = c.texel * (3.0f / 4.0f);
    EXPECT_NEAR(s.value.x, expected.x, 1e-4f) << c.uv.x << " " << c.uv.y;
    EXPECT_NEAR(s.value.y, expected.y, 1e-4f);
    EXPECT_NEAR(s.value.z, expected.z, 1e-4f);
  }
}

TEST(SpotLight, PhotonsCarryTheClosedFormFlux) {
  // Φ = 2π I [1 + (sin β − sin c) / (c − β)]: the beam's cap plus the linear ramp.
  for (auto [cutoff, beam] : {std::pair{20.0, 15.0}, std::pair{60.0, 10.0}, std::pair{45.0, 45.0}}) {
    const Vec3 origin(0.5f, -1, 2);
    const Matrix4 to_world = TranslateMatrix(origin) * RotateMatrix(50.0, Vec3(0, 1, 0));
    const LightSet lights =
        LightSet::Build({SpotDesc(Vec3(1.5f), float(cutoff), float(beam), to_world)}, {}, UnitBounds());
    const Vec3 axis = Normalize(FromMatrix(to_world).ApplyVector(Vec3(0, 0, 1)));
    const double c = cutoff * M_PI / 180, b = beam * M_PI / 180;
    const double flux = 2 * M_PI * 1.5 * (c > b ? 1 + (std::sin(b) - std::sin(c)) / (c - b) : 1 - std::cos(c));
    RunningStats power;
    Pcg32 rng(9, 3);
    for (int i = 0; i < 100000; ++i) {
      const PhotonSample p = lights.SamplePhoton(rng.NextFloat(), Uniform2(rng), Uniform2(rng));
      ASSERT_NEAR(Length(p.origin - origin), 0.0f, 1e-5f);
      ASSERT_GE(Dot(p.direction, axis), std::cos(c) - 1e-5);
      power.Add(p.power.y);
    }
    EXPECT_TRUE(MeanMatches(power, flux)) << cutoff << " " << beam;
  }
}

TEST(DirectionalLight, IrradianceIsEcosTheta) {
  EmitterDesc d;
  d.type = EmitterType::kDirectional;
  d.radiance = Vec3(2, 1, 0.5f);
  d.direction = Normalize(Vec3(1, -2, 0.5f));
  const LightSet lights = LightSet::Build({d}, {}, UnitBounds());
  EXPECT_FALSE(lights.HasEnvironment());  // no escaping ray sees a delta direction
  EXPECT_EQ(lights.Background(-d.direction), Vec3(0.0f));
  const LightSample s = lights.Sample(Vec3(3, 4, 5), 0.5f, Vec2(0.1f, 0.9f));
  EXPECT_TRUE(s.delta);
  EXPECT_TRUE(std::isinf(s.distance));
  EXPECT_NEAR(Length(s.wi + d.direction), 0.0f, 1e-6f);
  for (Vec3 n : {Vec3(0, 1, 0), Normalize(Vec3(-1, 2, 0)), Normalize(Vec3(0.3f, 1, 1))}) {
    const double cos_theta = std::max(0.0f, Dot(n, -d.direction));
    EXPECT_NEAR(s.value.x * std::max(0.0f, Dot(n, s.wi)), 2.0 * cos_theta, 1e-6);
  }
}

TEST(DirectionalLight, PhotonsCarryEPiRSquaredAndCrossTheSceneAlongTheDirection) {
  EmitterDesc d;
  d.type = EmitterType::kDirectional;
  d.radiance = Vec3(3.0f);
  d.direction = Normalize(Vec3(0.2f, -1, 0.4f));
  BBox bounds;
  bounds.Extend(Vec3(-1, 0, 2));
  bounds.Extend(Vec3(3, 2, 4));
  const LightSet lights = LightSet::Build({d}, {}, bounds);
  const Vec3 centre = bounds.Center();
  const float radius = 0.5f * Length(bounds.Extent());
  RunningStats power, through_disk;
  Pcg32 rng(5, 8);
  const float r_small = 0.7f;  // a disk about the centre facing the light receives E·π r²
  for (int i = 0; i < 200000; ++i) {
    const PhotonSample p = lights.SamplePhoton(rng.NextFloat(), Uniform2(rng), Uniform2(rng));
    ASSERT_NEAR(Length(p.direction - d.direction), 0.0f, 1e-6f);
    // The origin lies outside the bounding sphere, upstream of it.
    ASSERT_GE(Length(p.origin - centre), radius * (1 - 1e-5f));
    ASSERT_LT(Dot(p.origin - centre, d.direction), 0.0f);
    power.Add(p.power.x);
    const Vec3 to_centre = centre - p.origin;
    const Vec3 offset = to_centre - d.direction * Dot(to_centre, d.direction);
    through_disk.Add(Length(offset) < r_small ? p.power.x : 0.0);
  }
  EXPECT_TRUE(MeanMatches(power, 3.0 * M_PI * radius * radius));
  EXPECT_TRUE(MeanMatches(through_disk, 3.0 * M_PI * r_small * r_small));
}

/// A unit square [0, 1]² at height z facing down, with uv = (x, y) at its corners.
MeshSoA UvSquare(float z) {
  MeshSoA m = testing::DownFacingSquare(0, 1, 0, 1, z);
  // DownFacingSquare's corners: (0,0), (0,1), (1,1), (1,0).
  m.u = {0, 0, 1, 1};
  m.v = {0, 1, 1, 0};
  return m;
}

std::shared_ptr<const Texture> RampTexture() {
  // 4 × 2 texels of distinct colours, so a wrong uv shows.
  RgbImage image{4, 2, {}};
  for (int i = 0; i < 8; ++i) {
    image.rgb.push_back(0.5f + float(i));
    image.rgb.push_back(float(8 - i) * 0.25f);
    image.rgb.push_back(i % 2 ? 2.0f : 0.1f);
  }
  return std::make_shared<Texture>(std::move(image));
}

EmitterDesc TexturedArea(std::shared_ptr<const Texture> texture) {
  EmitterDesc d;
  d.type = EmitterType::kArea;
  d.radiance = Vec3(0.0f);
  d.texture = std::move(texture);
  d.mesh = 0;
  return d;
}

TEST(TexturedAreaLight, RadianceIsTheTextureAtTheHitsUv) {
  const auto texture = RampTexture();
  const LightSet lights = LightSet::Build({TexturedArea(texture)}, {UvSquare(1)}, UnitBounds());
  // Hand-computed: at a texel centre the bilinear lookup is the texel itself. Texel (col 1,
  // row 0 of the image) is at u = 1.5/4; lanes' texture rows run from v = 1 at row 0.
  const Vec3 at_texel = lights.AreaRadiance(0, Vec3(0, 0, -1), Vec3(0, 0, -1), TexturePoint(Vec2(0.375f, 0.75f)));
  EXPECT_NEAR(at_texel.x, 1.5f, 1e-5f);
  EXPECT_NEAR(at_texel.y, 1.75f, 1e-5f);
  EXPECT_NEAR(at_texel.z, 2.0f, 1e-5f);
  // Half-way between texels 1 and 2 of row 0: their mean.
  const Vec3 between = lights.AreaRadiance(0, Vec3(0, 0, -1), Vec3(0, 0, -1), TexturePoint(Vec2(0.5f, 0.75f)));
  EXPECT_NEAR(between.x, 2.0f, 1e-5f);
  EXPECT_NEAR(between.z, 1.05f, 1e-5f);
  // The back side stays dark.
  EXPECT_EQ(lights.AreaRadiance(0, Vec3(0, 0, -1), Vec3(0, 0, 1), TexturePoint(Vec2(0.5f, 0.75f))), Vec3(0.0f));
}

TEST(TexturedAreaLight, SamplesLookTheTextureUpAtTheirPoint) {
  const auto texture = RampTexture();
  const LightSet lights = LightSet::Build({TexturedArea(texture)}, {UvSquare(1)}, UnitBounds());
  Pcg32 rng(3, 3);
  const Vec3 x(0.3f, 0.6f, 0.0f);
  for (int i = 0; i < 2000; ++i) {
    const LightSample s = lights.Sample(x, rng.NextFloat(), Uniform2(rng));
    ASSERT_GT(s.pdf, 0.0f);
    const Vec3 p = x + s.wi * s.distance;
    // On this square uv = (x, y): the radiance the sample carries is the texture there.
    const Vec3 expected = texture->Eval(TexturePoint(Vec2(p.x, p.y)));
    ASSERT_NEAR(s.value.x * s.pdf, expected.x, 1e-3f * expected.x) << p.x << " " << p.y;
    ASSERT_NEAR(s.value.z * s.pdf, expected.z, 1e-3f * expected.z);
  }
}

TEST(TexturedAreaLight, IrradianceAndPhotonFluxMatchNumericalIntegration) {
  const auto texture = RampTexture();
  const LightSet lights = LightSet::Build({TexturedArea(texture)}, {UvSquare(1)}, UnitBounds());
  // E(x) = ∫ L(uv) cos θ cos θ' / r² dA and Φ = π ∫ L dA, by the midpoint rule.
  const Vec3 x(0.2f, 0.7f, 0.0f), n(0, 0, 1);
  const int m = 400;
  double e = 0, integral = 0;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const double px = (i + 0.5) / m, py = (j + 0.5) / m;
      const double l = texture->Eval(TexturePoint(Vec2(float(px), float(py)))).x;
      const double dx = px - x.x, dy = py - x.y, dz = 1.0;
      const double r2 = dx * dx + dy * dy + dz * dz;
      e += l * dz * dz / (r2 * r2) / (double(m) * m);
      integral += l / (double(m) * m);
    }
  RunningStats irradiance, flux;
  Pcg32 rng(12, 1);
  for (int i = 0; i < 100000; ++i) {
    const LightSample s = lights.Sample(x, rng.NextFloat(), Uniform2(rng));
    irradiance.Add(s.value.x * std::max(0.0f, Dot(n, s.wi)));
    flux.Add(lights.SamplePhoton(rng.NextFloat(), Uniform2(rng), Uniform2(rng)).power.x);
  }
  EXPECT_TRUE(MeanMatches(irradiance, e));
  EXPECT_TRUE(MeanMatches(flux, M_PI * integral));
}

TEST(PiecewiseBilinear2D, InvertLinearDensity) {
  EXPECT_FLOAT_EQ(InvertLinearDensity(1, 1, 0.3f), 0.3f);
  // Density 2s on [0, 1]: the cdf s², so r = 0.25 at s = 0.5.
  EXPECT_NEAR(InvertLinearDensity(0, 2, 0.25f), 0.5f, 1e-6f);
  // Density 2(1 − s): cdf 1 − (1 − s)², r = 0.75 at s = 0.5.
  EXPECT_NEAR(InvertLinearDensity(2, 0, 0.75f), 0.5f, 1e-6f);
  EXPECT_FLOAT_EQ(InvertLinearDensity(3, 1, 0.0f), 0.0f);
  EXPECT_FLOAT_EQ(InvertLinearDensity(3, 1, 1.0f), 1.0f);
}

TEST(PiecewiseBilinear2D, SamplesFollowTheBilinearDensity) {
  const int w = 5, h = 4;
  std::vector<float> values(w * h);
  Pcg32 rng(7, 7);
  for (float& v : values) v = rng.NextFloat() < 0.2f ? 0.0f : rng.NextFloat() * 3;
  const PiecewiseBilinear2D dist(values, w, h);
  // The density at a grid point is its value over the integral (cells' mean of corners).
  double integral = 0;
  for (int j = 0; j + 1 < h; ++j)
    for (int i = 0; i + 1 < w; ++i)
      integral += (values[j * w + i] + values[j * w + i + 1] + values[(j + 1) * w + i] + values[(j + 1) * w + i + 1]) /
                  4.0 / ((w - 1) * (h - 1));
  EXPECT_NEAR(dist.Pdf(Vec2(0.25f, 1.0f / 3)), values[1 * w + 1] / integral, 1e-4);
  Chi2Table table(16, 12, 0, 1, 0, 1);
  const uint64_t n = 400000;
  for (uint64_t i = 0; i < n; ++i) {
    float pdf = 0;
    const Vec2 p = dist.Sample(Uniform2(rng), &pdf);
    ASSERT_NEAR(pdf, dist.Pdf(p), 2e-3f * pdf + 1e-5f);
    table.Add(p.x, p.y);
  }
  table.IntegrateExpected([&](double x, double y) { return dist.Pdf(Vec2(float(x), float(y))); }, double(n));
  const Chi2Result r = table.Test(double(n), 5, 0.01);
  EXPECT_TRUE(r.passed) << r.Summary();
}

}  // namespace
}  // namespace lanes
