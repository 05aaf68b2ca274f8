#pragma once
// Distribution functions for the statistical tests (Nori's <test type="ttest"> and
// <test type="chi2test">).

#include <cstdint>

namespace lanes {

/// The regularised incomplete beta function I_x(a, b), for a, b > 0 and x in [0, 1]
/// (continued fraction, evaluated with the modified Lentz method).
double RegularizedIncompleteBeta(double a, double b, double x);

/// Two-sided p-value of Student's t statistic with `dof` degrees of freedom:
/// P(|T| >= |t|) = I_{dof/(dof+t²)}(dof/2, 1/2).
double StudentTTwoSidedPValue(double t, double dof);

/// The regularised lower incomplete gamma function P(a, x) = γ(a, x)/Γ(a), for a > 0, x >= 0.
double RegularizedGammaP(double a, double x);
/// Its complement Q(a, x) = 1 − P(a, x), computed directly so that small tails keep their
/// precision (a p-value of 1e-12 must not round to 0 through 1 − 0.999999999999).
double RegularizedGammaQ(double a, double x);

/// Survival function of the χ² distribution with `dof` degrees of freedom: P(X >= x), the
/// p-value of a χ² statistic x. Q(dof/2, x/2).
double Chi2SurvivalFunction(double x, double dof);

/// Šidák's per-test level for a family of `tests` independent tests that together keep the
/// significance level alpha: 1 − (1 − alpha)^(1/tests).
double SidakLevel(double alpha, int tests);

/// Running mean and variance (Welford 1962), mergeable (Chan et al. 1979) so that parallel
/// chunks combine in a fixed order into the same result for any thread count.
struct RunningStats {
  uint64_t count = 0;
  double mean = 0;
  double m2 = 0;  ///< sum of squared deviations from the mean

  void Add(double x) {
    ++count;
    const double delta = x - mean;
    mean += delta / double(count);
    m2 += delta * (x - mean);
  }
  void Merge(const RunningStats& o) {
    if (o.count == 0) return;
    const uint64_t n = count + o.count;
    const double delta = o.mean - mean;
    mean += delta * double(o.count) / double(n);
    m2 += o.m2 + delta * delta * double(count) * double(o.count) / double(n);
    count = n;
  }
  /// Unbiased sample variance.
  double Variance() const { return count > 1 ? m2 / double(count - 1) : 0.0; }
};

}  // namespace lanes
