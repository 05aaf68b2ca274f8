// Mitsuba's microfacet distributions (render/materials/microfacet_distribution.h): the
// normalisation of D and of the visible-normal density by quadrature, Sample against Pdf by
// χ² in both sampling modes, and D, G1 and the pdfs against closed forms written out here.
#include "render/materials/microfacet_distribution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/rng.h"
#include "harness/chi2.h"
#include "harness/statistics.h"

namespace lanes {
namespace {

constexpr double kPiD = 3.14159265358979323846;

struct Config {
  MicrofacetType type;
  float alpha_u, alpha_v;
};

std::string Describe(const MicrofacetDistribution& d) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s alpha_u %g alpha_v %g visible %d",
                d.type() == MicrofacetType::kBeckmann ? "beckmann" : "ggx", d.alpha_u(), d.alpha_v(),
                int(d.sample_visible()));
  return buf;
}

std::vector<Config> Configs() {
  std::vector<Config> out;
  for (MicrofacetType t : {MicrofacetType::kBeckmann, MicrofacetType::kGgx})
    for (auto [au, av] : {std::pair{0.05f, 0.05f}, {0.2f, 0.2f}, {0.6f, 0.6f}, {1.0f, 1.0f}, {0.1f, 0.4f},
                          {0.7f, 0.15f}})
      out.push_back({t, au, av});
  return out;
}

Vec3 FromAngle(double theta_deg, double phi_deg) {
  const double t = theta_deg * kPiD / 180, p = phi_deg * kPiD / 180;
  return Vec3(float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)), float(std::cos(t)));
}

/// ∫ f(m) dω over the upper hemisphere by the midpoint rule in (θ, φ), fine enough in θ for
/// the sharpest lobe tested (α = 0.05 spans about a hundred steps).
template <typename F>
double HemisphereIntegral(const F& f, int n_theta = 4000, int n_phi = 256) {
  const double dt = 0.5 * kPiD / n_theta, dp = 2 * kPiD / n_phi;
  double sum = 0;
  for (int i = 0; i < n_theta; ++i) {
    const double t = (i + 0.5) * dt, st = std::sin(t), ct = std::cos(t);
    double ring = 0;
    for (int j = 0; j < n_phi; ++j) {
      const double p = (j + 0.5) * dp;
      ring += f(Vec3(float(st * std::cos(p)), float(st * std::sin(p)), float(ct)));
    }
    sum += ring * st;
  }
  return sum * dt * dp;
}

TEST(MicrofacetDistribution, ProjectedAreaIsOne) {
  // ∫ D(m) cos θm dω = 1: the microfacets' projected area is the macro-surface's.
  for (const Config& c : Configs()) {
    const MicrofacetDistribution d(c.type, c.alpha_u, c.alpha_v);
    const double integral = HemisphereIntegral([&](Vec3 m) { return double(d.D(m)) * m.z; });
    EXPECT_NEAR(integral, 1.0, 2e-3) << Describe(d);
  }
}

/// The exact Smith G1 of the Beckmann distribution, 2/(1 + erf(a) + e^(−a²)/(a√π)) with
/// a = 1/(α tan θ) (Walter et al. 2007, eq. 27 before its rational approximation).
double ExactBeckmannG1(double a) { return 2.0 / (1.0 + std::erf(a) + std::exp(-a * a) / (a * std::sqrt(kPiD))); }

/// The roughness seen along the azimuth of v: √(cos²φ α_u² + sin²φ α_v²).
double ProjectedAlpha(Vec3 v, double au, double av) {
  const double r2 = double(v.x) * v.x + double(v.y) * v.y;
  if (r2 == 0) return au;
  return std::sqrt((v.x * v.x * au * au + v.y * v.y * av * av) / r2);
}

TEST(MicrofacetDistribution, VisibleNormalDensityIntegratesToOne) {
  for (const Config& c : Configs()) {
    const MicrofacetDistribution d(c.type, c.alpha_u, c.alpha_v, true);
    for (double theta : {0.0, 35.0, 70.0, 85.0}) {
      const Vec3 wi = FromAngle(theta, 40);
      const double integral = HemisphereIntegral([&](Vec3 m) { return double(d.Pdf(wi, m)); }, 2000, 128);
      // GGX's G1 is exact, so the density is normalised; Beckmann's G1 is Mitsuba's rational
      // approximation, off the exact one by up to 0.35%, and so is the integral.
      double expected = 1.0;
      if (c.type == MicrofacetType::kBeckmann && theta > 0) {
        const double a = 1.0 / (ProjectedAlpha(wi, c.alpha_u, c.alpha_v) * std::tan(theta * kPiD / 180));
        expected = d.G1(wi, Vec3(0, 0, 1)) / ExactBeckmannG1(a);
        EXPECT_NEAR(expected, 1.0, 3.6e-3) << Describe(d) << " " << theta;
      }
      EXPECT_NEAR(integral, expected, 2e-3) << Describe(d) << " at " << theta << " deg";
    }
  }
}

/// χ² of d.Sample(wi, ·) against d.Pdf(wi, ·) over (cos θm, φm), with a different density
/// when `density` is given (the negative control).
Chi2Result TestSampling(const MicrofacetDistribution& d, Vec3 wi, uint64_t stream, double level,
                        const MicrofacetDistribution* density = nullptr) {
  constexpr int kRes = 10;
  constexpr uint64_t kSamples = 200000;
  Chi2Table table(kRes, 2 * kRes, -1, 1, 0, 2 * kPiD);
  for (uint64_t k = 0; k < kSamples; ++k) {
    Pcg32 rng = SampleRng(23, stream, k);
    const float u0 = rng.NextFloat();
    const MicrofacetSample s = d.Sample(wi, Vec2(u0, rng.NextFloat()));
    const Vec2 c = DirectionToCosThetaPhi(s.m);
    table.Add(c.x, c.y);
  }
  const MicrofacetDistribution& pdf = density ? *density : d;
  table.IntegrateExpected(
      [&](double ct, double phi) { return double(pdf.Pdf(wi, CosThetaPhiToDirection(ct, phi))); }, double(kSamples));
  return table.Test(double(kSamples), 5, level);
}

TEST(MicrofacetDistribution, SamplingMatchesPdf) {
  const std::vector<Config> configs = Configs();
  const double angles[] = {0, 40, 80};
  // Per configuration: three incidences for visible normals, one for all normals (which
  // ignores wi).
  const int tests = int(configs.size()) * (int(std::size(angles)) + 1);
  const double level = SidakLevel(0.01, tests);
  uint64_t stream = 0;
  for (const Config& c : configs) {
    for (bool visible : {true, false}) {
      const MicrofacetDistribution d(c.type, c.alpha_u, c.alpha_v, visible);
      for (double theta : angles) {
        if (!visible && theta != angles[1]) continue;
        const Vec3 wi = FromAngle(theta, 25);
        const Chi2Result r = TestSampling(d, wi, stream++, level);
        EXPECT_TRUE(r.passed) << Describe(d) << " at " << theta << " deg: " << r.Summary();
      }
    }
  }
}

TEST(MicrofacetDistribution, SamplingTestDetectsAWrongRoughness) {
  for (bool visible : {true, false}) {
    const MicrofacetDistribution d(MicrofacetType::kGgx, 0.3f, 0.3f, visible);
    const MicrofacetDistribution wrong(MicrofacetType::kGgx, 0.33f, 0.3f, visible);
    EXPECT_FALSE(TestSampling(d, FromAngle(40, 25), 999, 0.01, &wrong).passed) << visible;
  }
}

TEST(MicrofacetDistribution, SampleReturnsItsPdf) {
  for (const Config& c : Configs())
    for (bool visible : {true, false}) {
      const MicrofacetDistribution d(c.type, c.alpha_u, c.alpha_v, visible);
      for (double theta : {0.0, 30.0, 60.0, 89.0}) {
        const Vec3 wi = FromAngle(theta, 70);
        for (uint64_t k = 0; k < 2000; ++k) {
          Pcg32 rng = SampleRng(4, uint64_t(theta), k);
          const float u0 = rng.NextFloat();
          const MicrofacetSample s = d.Sample(wi, Vec2(u0, rng.NextFloat()));
          ASSERT_NEAR(Length(s.m), 1.0f, 1e-5f) << Describe(d);
          ASSERT_GT(s.m.z, 0.0f) << Describe(d);
          if (visible) {
            ASSERT_GE(Dot(wi, s.m), 0.0f) << Describe(d);
          }
          const float pdf = d.Pdf(wi, s.m);
          if (pdf < 1e-6f) continue;  // far tails where D underflows
          ASSERT_NEAR(s.pdf, pdf, 2e-3f * pdf) << Describe(d) << " at " << theta << " deg";
        }
      }
    }
}

TEST(MicrofacetDistribution, ValuesMatchClosedForms) {
  const double au = 0.3, av = 0.12;
  const MicrofacetDistribution beckmann(MicrofacetType::kBeckmann, float(au), float(av), false);
  const MicrofacetDistribution ggx(MicrofacetType::kGgx, float(au), float(av), false);
  for (auto [theta, phi] : {std::pair{0.0, 0.0}, {10.0, 30.0}, {25.0, 100.0}, {40.0, 200.0}, {30.0, 300.0}}) {
    const Vec3 m = FromAngle(theta, phi);
    const double t = theta * kPiD / 180, p = phi * kPiD / 180;
    const double tan2 = std::tan(t) * std::tan(t), cos4 = std::pow(std::cos(t), 4);
    const double e = std::cos(p) * std::cos(p) / (au * au) + std::sin(p) * std::sin(p) / (av * av);
    const double d_beckmann = std::exp(-tan2 * e) / (kPiD * au * av * cos4);
    const double d_ggx = 1.0 / (kPiD * au * av * cos4 * std::pow(1 + tan2 * e, 2));
    EXPECT_NEAR(beckmann.D(m), d_beckmann, 1e-4 * d_beckmann) << theta << " " << phi;
    EXPECT_NEAR(ggx.D(m), d_ggx, 1e-4 * d_ggx) << theta << " " << phi;
    EXPECT_NEAR(beckmann.Pdf(m, m), d_beckmann * std::cos(t), 1e-4 * d_beckmann);
    // Masking of a direction v by the macro normal: G1 of the roughness along v's azimuth.
    const Vec3 n(0, 0, 1);
    const double alpha = std::sqrt(std::cos(p) * std::cos(p) * au * au + std::sin(p) * std::sin(p) * av * av);
    const double g_ggx = 2.0 / (1.0 + std::sqrt(1.0 + alpha * alpha * tan2));
    EXPECT_NEAR(ggx.G1(m, n), g_ggx, 1e-5) << theta << " " << phi;
    const double a = 1.0 / (alpha * std::tan(t));
    const double g_beckmann = theta == 0 || a >= 1.6 ? 1.0 : (3.535 * a + 2.181 * a * a) / (1 + 2.276 * a + 2.577 * a * a);
    EXPECT_NEAR(beckmann.G1(m, n), g_beckmann, 1e-5) << theta << " " << phi;
    if (theta > 0) {
      EXPECT_NEAR(beckmann.G1(m, n), ExactBeckmannG1(a), 3.6e-3 * ExactBeckmannG1(a));
    }
    EXPECT_NEAR(ggx.G(m, m, n), g_ggx * g_ggx, 1e-5);
  }
  // The visible-normal density at a fixed pair, D·G1(wi)·(wi·m)/cos θi written out.
  const MicrofacetDistribution vis(MicrofacetType::kGgx, float(au), float(av), true);
  const Vec3 wi = FromAngle(50, 20), m = Normalize(Vec3(0.2f, -0.1f, 1.0f));
  EXPECT_NEAR(vis.Pdf(wi, m), ggx.D(m) * ggx.G1(wi, m) * Dot(wi, m) / wi.z, 1e-6f * vis.Pdf(wi, m));
  // Sidedness: a microfacet facing away from v masks it completely; below the horizon D = 0.
  EXPECT_EQ(ggx.G1(Vec3(0.8f, 0, 0.6f), Normalize(Vec3(-2, 0, 1))), 0.0f);
  EXPECT_EQ(ggx.D(Vec3(0, 0.6f, -0.8f)), 0.0f);
  EXPECT_EQ(beckmann.D(Vec3(1, 0, 0)), 0.0f);
  // Where D·cos θ falls below 1e-20, Mitsuba's D is exactly 0 (the closed form is ~5e-70).
  EXPECT_EQ(beckmann.D(FromAngle(60, 300)), 0.0f);
  // Mitsuba's clamp of the roughness.
  EXPECT_EQ(MicrofacetDistribution(MicrofacetType::kGgx, 0.0f).alpha_u(), 1e-4f);
  EXPECT_TRUE(MicrofacetDistribution(MicrofacetType::kGgx, 0.3f).IsIsotropic());
  EXPECT_FALSE(ggx.IsIsotropic());
}

TEST(MicrofacetDistribution, ErfInvInvertsErf) {
  EXPECT_EQ(ErfInv(0.0f), 0.0f);
  for (int i = -999; i <= 999; i += 7) {
    const float x = float(i) / 1000.0f;
    EXPECT_NEAR(std::erf(ErfInv(x)), x, 2e-6f) << x;
  }
  EXPECT_NEAR(std::erf(ErfInv(0.999999f)), 0.999999f, 1e-6f);
}

}  // namespace
}  // namespace lanes
