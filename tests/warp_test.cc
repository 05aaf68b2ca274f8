// Every warp of core/warp.h against its own density with Pearson's χ² test (fixed seeds),
// plus checks that each density integrates to 1 over its domain and negative controls that
// show a wrong density is caught.
#include <gtest/gtest.h>

#include <cmath>

#include "harness/chi2.h"
#include "core/rng.h"
#include "harness/statistics.h"
#include "core/warp.h"
#include "harness/sampling_chi2.h"

namespace lanes {
namespace {

constexpr uint64_t kSamples = 400000;

SamplingChi2Options Options(uint64_t seed) {
  SamplingChi2Options o;
  o.sample_count = kSamples;
  o.seed = seed;
  o.level = 0.01;
  return o;
}

struct WarpCase {
  WarpKind kind;
  WarpParams params;
};

std::string Describe(const WarpCase& c) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s alpha=%g kd=%g theta=%g", WarpKindName(c.kind), c.params.alpha, c.params.kd,
                c.params.theta_deg);
  return buf;
}

std::vector<WarpCase> AllWarpCases() {
  std::vector<WarpCase> cases;
  for (WarpKind k : {WarpKind::kSquare, WarpKind::kTent, WarpKind::kDisk, WarpKind::kUniformSphere,
                     WarpKind::kUniformHemisphere, WarpKind::kCosineHemisphere})
    cases.push_back({k, {}});
  for (float alpha : {0.05f, 0.3f, 1.0f}) cases.push_back({WarpKind::kBeckmann, {alpha, 0, 0}});
  for (float alpha : {0.05f, 0.4f, 2.0f})
    for (float theta : {0.0f, 50.0f, 85.0f}) cases.push_back({WarpKind::kGgxVisibleNormal, {alpha, 0, theta}});
  for (float alpha : {0.1f, 0.6f})
    for (float theta : {10.0f, 70.0f}) cases.push_back({WarpKind::kMicrofacetBrdf, {alpha, 0.3f, theta}});
  return cases;
}

TEST(WarpChi2, EveryWarpMatchesItsDensity) {
  const std::vector<WarpCase> cases = AllWarpCases();
  SamplingChi2Options options = Options(1);
  // The family is Šidák-corrected so that the whole test fails spuriously with probability 1%.
  options.level = SidakLevel(0.01, int(cases.size()));
  for (size_t i = 0; i < cases.size(); ++i) {
    options.stream = i;
    const Chi2Result r = Chi2TestWarp(cases[i].kind, cases[i].kind, cases[i].params, options);
    EXPECT_TRUE(r.passed) << Describe(cases[i]) << ": " << r.Summary();
    EXPECT_GT(r.dof, 0) << Describe(cases[i]);
  }
}

TEST(WarpChi2, WrongDensitiesAreDetected) {
  // Cosine-weighted samples claimed uniform, and the reverse.
  EXPECT_FALSE(Chi2TestWarp(WarpKind::kCosineHemisphere, WarpKind::kUniformHemisphere, {}, Options(2)).passed);
  EXPECT_FALSE(Chi2TestWarp(WarpKind::kUniformHemisphere, WarpKind::kCosineHemisphere, {}, Options(2)).passed);
  // Hemisphere samples against the sphere's density: half the expected mass never arrives.
  EXPECT_FALSE(Chi2TestWarp(WarpKind::kUniformHemisphere, WarpKind::kUniformSphere, {}, Options(2)).passed);
  // Tent samples against the uniform disk: same domain, wrong shape.
  EXPECT_FALSE(Chi2TestWarp(WarpKind::kTent, WarpKind::kDisk, {}, Options(2)).passed);
  // Beckmann normals against the visible-normal density of GGX at normal incidence.
  EXPECT_FALSE(Chi2TestWarp(WarpKind::kBeckmann, WarpKind::kGgxVisibleNormal, {0.3f, 0, 0}, Options(2)).passed);
}

TEST(WarpChi2, SubtlyWrongRoughnessIsDetected) {
  // Beckmann samples of alpha 0.3 against the density of alpha 0.33: a 10% error in the lobe
  // width must not slip through at these sample counts.
  const int res = 10;
  Chi2Table table(res, 2 * res, -1, 1, 0, 2 * 3.14159265358979323846);
  for (uint64_t k = 0; k < kSamples; ++k) {
    Pcg32 rng = SampleRng(3, 0, k);
    const float u0 = rng.NextFloat();
    const Vec2 c = DirectionToCosThetaPhi(SquareToBeckmann(Vec2(u0, rng.NextFloat()), 0.3f));
    table.Add(c.x, c.y);
  }
  table.IntegrateExpected([](double ct, double phi) { return BeckmannPdf(CosThetaPhiToDirection(ct, phi), 0.33f); },
                          double(kSamples));
  EXPECT_FALSE(table.Test(double(kSamples), 5, 0.01).passed);
}

/// ∫ density over the warp's domain, by the same quadrature the χ² test uses.
double DensityIntegral(WarpKind kind, const WarpParams& p) {
  // Planar densities over [−1, 1]² (which holds the square's [0, 1]² with exact cell edges),
  // directional ones over (cos θ, φ).
  const bool planar = IsPlanarWarp(kind);
  Chi2Table table(planar ? 8 : 10, planar ? 8 : 20, -1, 1, planar ? -1 : 0, planar ? 1 : 2 * 3.14159265358979323846);
  if (IsPlanarWarp(kind)) {
    table.IntegrateExpected(
        [&](double x, double y) {
          switch (kind) {
            case WarpKind::kSquare: return double(UniformSquarePdf(Vec2(float(x), float(y))));
            case WarpKind::kTent: return double(TentPdf(Vec2(float(x), float(y))));
            default: return double(UniformDiskPdf(Vec2(float(x), float(y))));
          }
        },
        1e6, 14);
  } else {
    table.IntegrateExpected(
        [&](double ct, double phi) {
          const Vec3 w = CosThetaPhiToDirection(ct, phi);
          switch (kind) {
            case WarpKind::kUniformSphere: return double(UniformSpherePdf(w));
            case WarpKind::kUniformHemisphere: return double(UniformHemispherePdf(w));
            case WarpKind::kCosineHemisphere: return double(CosineHemispherePdf(w));
            case WarpKind::kBeckmann: return double(BeckmannPdf(w, p.alpha));
            default: {
              const float t = p.theta_deg * kPi / 180;
              return double(GgxVisibleNormalPdf(Vec3(std::sin(t), 0, std::cos(t)), w, p.alpha));
            }
          }
        },
        1e6, 14);
  }
  double total = 0;
  for (double e : table.expected()) total += e;
  return total / 1e6;
}

TEST(WarpDensity, EveryDensityIntegratesToOne) {
  for (WarpKind k : {WarpKind::kSquare, WarpKind::kTent, WarpKind::kDisk, WarpKind::kUniformSphere,
                     WarpKind::kUniformHemisphere, WarpKind::kCosineHemisphere})
    EXPECT_NEAR(DensityIntegral(k, {}), 1.0, 1e-3) << WarpKindName(k);
  for (float alpha : {0.1f, 0.5f, 1.5f}) {
    EXPECT_NEAR(DensityIntegral(WarpKind::kBeckmann, {alpha, 0, 0}), 1.0, 1e-3) << alpha;
    for (float theta : {0.0f, 40.0f, 80.0f})
      EXPECT_NEAR(DensityIntegral(WarpKind::kGgxVisibleNormal, {alpha, 0, theta}), 1.0, 2e-3) << alpha << " " << theta;
  }
}

TEST(WarpDensity, SamplesStayInTheirDomains) {
  for (uint64_t k = 0; k < 10000; ++k) {
    Pcg32 rng = SampleRng(4, 0, k);
    const float u0 = rng.NextFloat();
    const Vec2 u(u0, rng.NextFloat());
    const Vec2 t = SquareToTent(u);
    EXPECT_LE(std::fabs(t.x), 1.0f);
    EXPECT_LE(std::fabs(t.y), 1.0f);
    const Vec2 d = SquareToUniformDisk(u);
    EXPECT_LE(d.x * d.x + d.y * d.y, 1.0f + 1e-6f);
    for (Vec3 w : {SquareToUniformSphere(u), SquareToUniformHemisphere(u), SquareToCosineHemisphere(u),
                   SquareToBeckmann(u, 0.2f), SquareToGgxVisibleNormal(u, Normalize(Vec3(0.5f, 0.2f, 0.3f)), 0.4f)})
      EXPECT_NEAR(Length(w), 1.0f, 1e-5f);
    EXPECT_GE(SquareToBeckmann(u, 0.2f).z, 0.0f);
    EXPECT_GT(SquareToGgxVisibleNormal(u, Vec3(0, 0, 1), 0.4f).z, 0.0f);
  }
  // The tent's CDF inverse at the ends and the middle.
  EXPECT_FLOAT_EQ(IntervalToTent(0.0f), -1.0f);
  EXPECT_FLOAT_EQ(IntervalToTent(0.5f), 0.0f);
  EXPECT_NEAR(IntervalToTent(0.125f), -0.5f, 1e-6f);  // CDF(−1/2) = (1/2)²/2
}

TEST(WarpDensity, TentAndDiskDensitiesAtKnownPoints) {
  EXPECT_FLOAT_EQ(TentPdf(Vec2(0, 0)), 1.0f);
  EXPECT_FLOAT_EQ(TentPdf(Vec2(0.5f, -0.5f)), 0.25f);
  EXPECT_FLOAT_EQ(TentPdf(Vec2(1.5f, 0)), 0.0f);
  EXPECT_FLOAT_EQ(UniformDiskPdf(Vec2(0.5f, 0.5f)), kInvPi);
  EXPECT_FLOAT_EQ(UniformDiskPdf(Vec2(0.8f, 0.8f)), 0.0f);
  EXPECT_FLOAT_EQ(UniformSquarePdf(Vec2(1.5f, 0.5f)), 0.0f);
}

}  // namespace
}  // namespace lanes
