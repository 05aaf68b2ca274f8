// The χ² machinery (harness/chi2.h) and the distribution functions behind it: published table
// values, quadrature of known integrals, and histograms that must pass or fail.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "harness/chi2.h"
#include "core/rng.h"
#include "harness/statistics.h"

namespace lanes {
namespace {

TEST(Chi2Statistics, IncompleteGammaClosedForms) {
  // Q(1, x) = e^−x; P(1/2, x) = erf(√x).
  for (double x : {0.01, 0.5, 1.0, 3.0, 10.0, 40.0}) {
    EXPECT_NEAR(RegularizedGammaQ(1, x), std::exp(-x), 1e-13 + 1e-12 * std::exp(-x)) << x;
    EXPECT_NEAR(RegularizedGammaP(0.5, x), std::erf(std::sqrt(x)), 1e-12) << x;
    EXPECT_NEAR(RegularizedGammaP(3.7, x) + RegularizedGammaQ(3.7, x), 1.0, 1e-12) << x;
  }
  EXPECT_EQ(RegularizedGammaQ(2, 0), 1.0);
  EXPECT_EQ(RegularizedGammaP(2, 0), 0.0);
  // Small tails keep their relative precision: Q(1, 700) = e^−700.
  EXPECT_NEAR(RegularizedGammaQ(1, 700) / std::exp(-700.0), 1.0, 1e-9);
}

TEST(Chi2Statistics, SurvivalFunctionMatchesTables) {
  // Upper critical values of χ²: (dof, x at p = 0.05) and (dof, x at p = 0.01).
  EXPECT_NEAR(Chi2SurvivalFunction(3.841, 1), 0.05, 1e-4);
  EXPECT_NEAR(Chi2SurvivalFunction(18.307, 10), 0.05, 1e-4);
  EXPECT_NEAR(Chi2SurvivalFunction(124.342, 100), 0.05, 1e-4);
  EXPECT_NEAR(Chi2SurvivalFunction(6.635, 1), 0.01, 2e-5);
  EXPECT_NEAR(Chi2SurvivalFunction(23.209, 10), 0.01, 2e-5);
  // dof 2 is an exponential.
  EXPECT_NEAR(Chi2SurvivalFunction(5.0, 2), std::exp(-2.5), 1e-12);
}

TEST(Chi2Statistics, SidakLevel) {
  EXPECT_NEAR(SidakLevel(0.01, 1), 0.01, 1e-15);
  // Ten tests at the corrected level fail together with probability α.
  const double l = SidakLevel(0.05, 10);
  EXPECT_NEAR(1 - std::pow(1 - l, 10), 0.05, 1e-12);
  EXPECT_LT(l, 0.05 / 10 + 1e-3);
}

TEST(Chi2Quadrature, AdaptiveSimpsonIntegratesKnownFunctions) {
  // Cubics are exact under Simpson's rule.
  auto cubic = [](double x, double y) { return x * x * x + 2 * x * y * y - y + 1; };
  // ∫0^2∫−1^1: x³ → 2·4 = 8; 2xy² → 2·2·(2/3) = 8/3; −y → 0; 1 → 4.
  EXPECT_NEAR(AdaptiveSimpson2D(cubic, 0, -1, 2, 1, 1e-12, 8), 8 + 8.0 / 3 + 4, 1e-10);
  // A narrow Gaussian bump needs the adaptive refinement: ∫∫ exp(−(x²+y²)/(2s²)) = 2π s².
  const double s = 0.01;
  auto bump = [s](double x, double y) { return std::exp(-(x * x + y * y) / (2 * s * s)); };
  EXPECT_NEAR(AdaptiveSimpson2D(bump, -1, -1, 1, 1, 1e-9, 14), 2 * 3.14159265358979 * s * s, 1e-7);
  // A step: the integral of the indicator of x + y < 0.5 over the unit square is 1/8.
  auto step = [](double x, double y) { return x + y < 0.5 ? 1.0 : 0.0; };
  EXPECT_NEAR(AdaptiveSimpson2D(step, 0, 0, 1, 1, 1e-7, 12), 0.125, 1e-3);
}

TEST(Chi2Pearson, PoolsSmallCellsAndCountsDegreesOfFreedom) {
  // Three large cells and two below the minimum, which pool into one: 4 cells, dof 3.
  const std::vector<double> expected = {100, 200, 300, 2, 3};
  const std::vector<double> observed = {110, 190, 305, 1, 4};
  const Chi2Result r = PearsonChi2(observed, expected, 605, 5, 0.01);
  EXPECT_EQ(r.pooled_cells, 2);
  EXPECT_EQ(r.dof, 3);
  const double stat = 100.0 / 100 + 100.0 / 200 + 25.0 / 300 + 0.0 / 5;
  EXPECT_NEAR(r.statistic, stat, 1e-12);
  EXPECT_NEAR(r.p_value, Chi2SurvivalFunction(stat, 3), 1e-12);
  EXPECT_TRUE(r.passed);
}

TEST(Chi2Pearson, SamplesWhereTheDensityIsZeroFail) {
  // Many samples in a cell the density says cannot be reached.
  const Chi2Result r = PearsonChi2({500, 500, 50}, {525, 525, 0}, 1050, 5, 0.01);
  EXPECT_TRUE(r.stray_failure);
  EXPECT_FALSE(r.passed);
  // A handful among a million is rounding at the edge of the support, not an error.
  const Chi2Result ok = PearsonChi2({500000, 500000, 3}, {500001.5, 500001.5, 0}, 1000003, 5, 0.01);
  EXPECT_FALSE(ok.stray_failure);
  EXPECT_TRUE(ok.passed);
}

TEST(Chi2Table, UniformSamplesPassAndSkewedSamplesFail) {
  // Uniform samples of [0,1]² against the uniform density pass; the same samples squared in x
  // (density 1/(2√x)) against the uniform density fail: the negative control.
  Chi2Table fair(10, 10, 0, 1, 0, 1), skewed(10, 10, 0, 1, 0, 1);
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    Pcg32 rng = SampleRng(7, 0, uint64_t(k));
    const double x = rng.NextFloat(), y = rng.NextFloat();
    fair.Add(x, y);
    skewed.Add(x * x, y);
  }
  auto uniform = [](double, double) { return 1.0; };
  fair.IntegrateExpected(uniform, n);
  skewed.IntegrateExpected(uniform, n);
  double total = 0;
  for (double e : fair.expected()) total += e;
  EXPECT_NEAR(total, n, 1e-6 * n);
  const Chi2Result good = fair.Test(n, 5, 0.01), bad = skewed.Test(n, 5, 0.01);
  EXPECT_TRUE(good.passed) << good.Summary();
  EXPECT_FALSE(bad.passed) << bad.Summary();
  EXPECT_LT(bad.p_value, 1e-12);
}

TEST(Chi2Table, PassRateMatchesTheSignificanceLevel) {
  // Under the null hypothesis the test must fail about α of the time, not never: 400
  // independent multinomial histograms at α = 0.1 fail 40 ± 6 times (binomial sd); accept a
  // 4-sd band so the check itself fails with probability ~1e-4 (fixed seed: deterministic).
  std::mt19937_64 gen(12345);
  std::uniform_real_distribution<double> uni(0, 1);
  int failures = 0;
  const int trials = 400, n = 2000;
  for (int t = 0; t < trials; ++t) {
    Chi2Table table(5, 4, 0, 1, 0, 1);
    for (int k = 0; k < n; ++k) table.Add(uni(gen), uni(gen));
    table.IntegrateExpected([](double, double) { return 1.0; }, n);
    failures += !table.Test(n, 5, 0.1).passed;
  }
  EXPECT_GT(failures, 40 - 4 * 6);
  EXPECT_LT(failures, 40 + 4 * 6);
}

TEST(Chi2Table, DirectionCoordinatesRoundTrip) {
  for (double c : {-0.9, -0.1, 0.3, 0.99})
    for (double phi : {0.1, 2.0, 4.0, 6.2}) {
      const Vec2 back = DirectionToCosThetaPhi(CosThetaPhiToDirection(c, phi));
      EXPECT_NEAR(back.x, c, 1e-6);
      EXPECT_NEAR(back.y, phi, 1e-5);
    }
}

}  // namespace
}  // namespace lanes
