#include "harness/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lanes {
namespace {

/// Continued fraction for I_x(a, b), converging quickly for x < (a + 1)/(a + b + 2).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr int kMaxIterations = 10000;
  constexpr double kEpsilon = 1e-15, kTiny = 1e-300;
  const double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= kMaxIterations; ++m) {
    const int m2 = 2 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1) < kEpsilon) break;
  }
  return h;
}

constexpr int kGammaMaxIterations = 100000;
constexpr double kGammaEpsilon = 1e-15;

/// P(a, x) by its power series γ(a, x) = e^−x x^a Σ x^n / (a (a+1) ... (a+n)); converges fast
/// for x < a + 1.
double GammaPSeries(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < kGammaMaxIterations; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::fabs(term) < std::fabs(sum) * kGammaEpsilon) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

/// Q(a, x) by Legendre's continued fraction for Γ(a, x) (modified Lentz), for x >= a + 1.
double GammaQContinuedFraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1 - a, c = 1 / kTiny, d = 1 / b, h = d;
  for (int i = 1; i < kGammaMaxIterations; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1) < kGammaEpsilon) break;
  }
  return h * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

}  // namespace

double RegularizedGammaP(double a, double x) {
  if (!(x > 0)) return 0.0;
  if (std::isinf(x)) return 1.0;
  return x < a + 1 ? GammaPSeries(a, x) : 1.0 - GammaQContinuedFraction(a, x);
}

double RegularizedGammaQ(double a, double x) {
  if (!(x > 0)) return std::isnan(x) ? 0.0 : 1.0;
  if (std::isinf(x)) return 0.0;
  return x < a + 1 ? 1.0 - GammaPSeries(a, x) : GammaQContinuedFraction(a, x);
}

double Chi2SurvivalFunction(double x, double dof) { return RegularizedGammaQ(0.5 * dof, 0.5 * x); }

double SidakLevel(double alpha, int tests) { return 1.0 - std::pow(1.0 - alpha, 1.0 / double(std::max(tests, 1))); }

double RegularizedIncompleteBeta(double a, double b, double x) {
  if (!(x > 0)) return 0.0;
  if (!(x < 1)) return 1.0;
  // ln of x^a (1-x)^b / (a B(a, b)), via lgamma.
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) +
                           b * std::log1p(-x);
  const double front = std::exp(log_front);
  if (x < (a + 1) / (a + b + 2)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, 1 - x) / b;
}

double StudentTTwoSidedPValue(double t, double dof) {
  if (std::isnan(t)) return 0.0;
  if (std::isinf(t)) return 0.0;
  return RegularizedIncompleteBeta(0.5 * dof, 0.5, dof / (dof + t * t));
}

}  // namespace lanes
