// Mitsuba's conductor plugins end to end: the scene parameters reach the BSDF, bad ones are
// refused at their location, and a rough perfect reflector in a white furnace renders, pixel
// by pixel, its single-scattering albedo at the pixel's incidence.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "harness/chi2.h"
#include "harness/statistics.h"
#include "render/assembly/scene_loader.h"
#include "render/materials/conductor_presets.h"
#include "render/renderer.h"
#include "mitsuba_test_util.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::ExpectErrorWith;
using testing::LoadMitsuba;
using testing::TempDir;
using testing::WriteFile;

constexpr double kPiD = 3.14159265358979323846;

/// The BSDF of the one sphere of a scene made of `bsdf`.
Bsdf SphereBsdf(const TempDir& dir, const std::string& bsdf) {
  Scene s = LoadMitsuba(dir, "<sensor type=\"perspective\"/><shape type=\"sphere\">" + bsdf + "</shape>");
  EXPECT_EQ(s.bsdfs.size(), 1u);
  return s.bsdfs.empty() ? Bsdf{} : s.bsdfs[0];
}

TEST(MitsubaConductorScene, ParametersReachTheBsdf) {
  TempDir dir;
  const Bsdf none = SphereBsdf(dir, R"(<bsdf type="conductor"/>)");
  EXPECT_EQ(none.type, BsdfType::kConductor);
  EXPECT_EQ(none.conductor_eta.value, Vec3(0.0f));
  EXPECT_EQ(none.conductor_k.value, Vec3(1.0f));
  const Bsdf gold = SphereBsdf(dir, R"(<bsdf type="conductor"><string name="material" value="Au"/>
    <rgb name="specular_reflectance" value="0.5, 0.6, 0.7"/></bsdf>)");
  EXPECT_EQ(gold.conductor_eta.value, FindConductorPreset("Au")->eta);
  EXPECT_EQ(gold.conductor_k.value, FindConductorPreset("Au")->k);
  EXPECT_EQ(gold.specular_reflectance.value, Vec3(0.5f, 0.6f, 0.7f));
  const Bsdf rough = SphereBsdf(dir, R"(<bsdf type="roughconductor"/>)");
  EXPECT_EQ(rough.type, BsdfType::kMitsubaRoughConductor);
  EXPECT_EQ(rough.distribution, MicrofacetType::kBeckmann);
  EXPECT_EQ(rough.alpha_u.value.x, 0.1f);
  EXPECT_EQ(rough.alpha_v.value.x, 0.1f);
  EXPECT_TRUE(rough.sample_visible);
  EXPECT_EQ(rough.conductor_k.value, Vec3(1.0f));
  const Bsdf aniso = SphereBsdf(dir, R"(<bsdf type="roughconductor"><string name="distribution" value="GGX"/>
    <float name="alpha_u" value="0.05"/><float name="alpha_v" value="0.3"/><boolean name="sample_visible" value="false"/>
    <rgb name="eta" value="0.2, 0.9, 1.1"/><rgb name="k" value="3.9, 2.4, 2.1"/></bsdf>)");
  EXPECT_EQ(aniso.distribution, MicrofacetType::kGgx);
  EXPECT_EQ(aniso.alpha_u.value.x, 0.05f);
  EXPECT_EQ(aniso.alpha_v.value.x, 0.3f);
  EXPECT_FALSE(aniso.sample_visible);
  EXPECT_TRUE(aniso.Anisotropic());
  EXPECT_EQ(aniso.conductor_eta.value, Vec3(0.2f, 0.9f, 1.1f));
  // eta without k: Mitsuba's k default of 1.
  const Bsdf eta_only = SphereBsdf(dir, R"(<bsdf type="roughconductor"><float name="eta" value="1.5"/></bsdf>)");
  EXPECT_EQ(eta_only.conductor_eta.value, Vec3(1.5f));
  EXPECT_EQ(eta_only.conductor_k.value, Vec3(1.0f));
}

TEST(MitsubaConductorScene, BadParametersAreRefusedWhereTheyAre) {
  TempDir dir;
  const std::string at = dir.File("m.xml") + ":";
  auto load = [&](const std::string& bsdf) {
    LoadMitsuba(dir, "<sensor type=\"perspective\"/><shape type=\"sphere\">\n" + bsdf + "</shape>");
  };
  ExpectErrorWith([&] { load(R"(<bsdf type="conductor"><string name="material" value="Unobtainium"/></bsdf>)"); },
                  at + "3:", "unknown conductor material 'Unobtainium'");
  ExpectErrorWith([&] { load(R"(<bsdf type="conductor"><string name="material" value="Au"/><float name="eta" value="1"/></bsdf>)"); },
                  at + "3:", "either a material or eta");
  ExpectErrorWith([&] { load(R"(<bsdf type="conductor"><string name="material" value="Au"/><float name="k" value="1"/></bsdf>)"); },
                  at + "3:", "'k' is only read together with 'eta'");
  ExpectErrorWith([&] { load(R"(<bsdf type="roughconductor"><string name="distribution" value="phong"/></bsdf>)"); },
                  at + "3:", "unknown microfacet distribution 'phong'");
  ExpectErrorWith([&] { load(R"(<bsdf type="roughconductor"><float name="alpha_u" value="0.1"/></bsdf>)"); },
                  at + "3:", "both 'alpha_u' and 'alpha_v'");
  ExpectErrorWith([&] { load(R"(<bsdf type="roughconductor"><float name="alpha" value="0.1"/>
    <float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.1"/></bsdf>)"); },
                  at + "3:", "either 'alpha' or 'alpha_u'");
  ExpectErrorWith([&] { load(R"(<bsdf type="roughconductor"><float name="alpha" value="-0.1"/></bsdf>)"); },
                  at + "3:", "'alpha' must be finite and >= 0");
  ExpectErrorWith([&] { load(R"(<bsdf type="conductor"><float name="alpha" value="0.1"/></bsdf>)"); },
                  at + "3:", "alpha");
}

/// The z with P(|N(0,1)| > z) = level, by bisection on erfc.
double TwoSidedNormalQuantile(double level) {
  double lo = 0, hi = 40;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erfc(mid / std::sqrt(2.0)) > level ? lo : hi) = mid;
  }
  return lo;
}

/// A white furnace: a unit sphere of roughconductor (material none, F = 1) under a constant
/// sky of radiance 1, seen from `distance` with a narrow field of view. The sphere is convex
/// and reflects only upward, so each camera ray's radiance is the BSDF's single-scattering
/// albedo E(θ) at its incidence: 1 minus what Smith masking-shadowing loses.
void CheckFurnace(const std::string& distribution, float alpha) {
  constexpr int kSide = 16, kSpp = 256;
  constexpr double kDistance = 20, kFov = 6.4;  // degrees; the sphere fills most of the frame
  TempDir dir;
  Scene s = LoadMitsuba(dir, R"(<integrator type="moment"><integrator type="path" name="p"/></integrator>
<sensor type="perspective"><float name="fov" value=")" + std::to_string(kFov) + R"("/>
  <transform name="to_world"><lookat origin="0, 0, )" + std::to_string(kDistance) + R"(" target="0, 0, 0" up="0, 1, 0"/></transform>
  <sampler type="independent"><integer name="sample_count" value=")" + std::to_string(kSpp) + R"("/></sampler>
  <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/><rfilter type="box"/></film></sensor>
<shape type="sphere"><bsdf type="roughconductor"><string name="distribution" value=")" + distribution +
                                 R"("/><float name="alpha" value=")" + std::to_string(alpha) + R"("/></bsdf></shape>
<emitter type="constant"><float name="radiance" value="1"/></emitter>)");
  const Bsdf bsdf = s.bsdfs.at(0);
  s.BuildAccel();
  const RenderResult r = Render(s, RenderOptions{});
  ASSERT_EQ(r.moment2.size(), r.rgb.size());

  // E(θ) by quadrature of f·cos over the hemisphere, every degree, interpolated linearly.
  std::vector<double> albedo(91);
  for (int d = 0; d <= 90; ++d) {
    const double t = std::min(d, 89) * kPiD / 180;  // at exactly 90° nothing is reflected
    const Vec3 wi(float(std::sin(t)), 0.0f, float(std::cos(t)));
    albedo[size_t(d)] = d == 90 ? 0.0
                                : AdaptiveSimpson2D(
                                      [&](double ct, double phi) {
                                        return double(bsdf.Eval(wi, CosThetaPhiToDirection(ct, phi), Vec2()).x) * ct;
                                      },
                                      0, 0, 1, 2 * kPiD, 1e-6, 14);
  }
  auto albedo_at = [&](double theta) {
    const double d = theta * 180 / kPiD;
    const int i = std::min(89, int(d));
    return albedo[size_t(i)] + (d - i) * (albedo[size_t(i) + 1] - albedo[size_t(i)]);
  };
  // The incidence at a film point (fx, fy in [0, 1]²): the camera ray's angle with the
  // sphere's normal, or −1 for a miss.
  const double half = std::tan(kFov * kPiD / 360);
  auto incidence = [&](double fx, double fy) {
    const Vec3 d = Normalize(Vec3(float((2 * fx - 1) * half), float((1 - 2 * fy) * half), -1.0f));
    const double b = kDistance * d.z, c = kDistance * kDistance - 1;  // |o + t d|² = 1, o = (0, 0, D)
    const double disc = b * b - c;
    if (disc <= 0) return -1.0;
    const double t = -b - std::sqrt(disc);
    const Vec3 p(float(t * d.x), float(t * d.y), float(kDistance + t * d.z));
    return std::acos(std::min(1.0, double(-Dot(d, Normalize(p)))));
  };
  int inside = 0, checked = 0;
  double total_dev = 0, total_var = 0;
  const double level = SidakLevel(0.01, kSide * kSide);
  const double z = TwoSidedNormalQuantile(level);
  for (int y = 0; y < kSide; ++y)
    for (int x = 0; x < kSide; ++x) {
      // The pixel's expectation: E averaged over its area (16 × 16 points), 1 where the sky shows.
      double expected = 0;
      bool all_hit = true;
      constexpr int kSub = 16;
      for (int j = 0; j < kSub; ++j)
        for (int i = 0; i < kSub; ++i) {
          const double th = incidence((x + (i + 0.5) / kSub) / kSide, (y + (j + 0.5) / kSub) / kSide);
          all_hit &= th >= 0;
          expected += th < 0 ? 1.0 : albedo_at(th);
        }
      expected /= kSub * kSub;
      const size_t p = size_t(y * kSide + x) * 3 + 1;
      const double mean = r.rgb[p], var = std::max(0.0, double(r.moment2[p]) - mean * mean) / kSpp;
      // Every pixel keeps at most the sky's radiance, within noise.
      EXPECT_LE(mean, 1.0 + z * std::sqrt(var) + 1e-4) << x << "," << y;
      if (!all_hit) continue;  // the silhouette: the pixel grid's estimate of the split is coarse
      ++inside;
      ++checked;
      EXPECT_NEAR(mean, expected, z * std::sqrt(var) + 2e-3) << distribution << " " << alpha << " pixel " << x << "," << y;
      total_dev += mean - expected;
      total_var += var;
    }
  ASSERT_GT(inside, 100);
  // All the sphere's pixels together: the mean deviation within 4 standard errors.
  EXPECT_NEAR(total_dev / checked, 0.0, 4 * std::sqrt(total_var) / checked + 5e-4) << distribution << " " << alpha;
}

TEST(MitsubaConductorScene, RoughPerfectReflectorInAFurnaceKeepsItsSingleScatteringAlbedo) {
  CheckFurnace("beckmann", 0.2f);
  CheckFurnace("ggx", 1.0f);
}

}  // namespace
}  // namespace lanes
