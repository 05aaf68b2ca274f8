#pragma once
// Pearson's χ² goodness-of-fit test of a 2D sampler against the density it claims: a
// histogram of samples over a rectangle of cells, expected counts from integrating the
// density over each cell, cells of small expectation pooled. This is the test behind Nori's
// <test type="chi2test"> and warptest (Jakob, Nori's hypothesis.h, after Pearson 1900).

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.h"

namespace lanes {

/// The verdict of one χ² test.
struct Chi2Result {
  double statistic = 0;       ///< Pearson's Σ (O − E)²/E over the (pooled) cells
  int dof = 0;                ///< degrees of freedom: cells used − 1
  double p_value = 1;         ///< P(χ²_dof >= statistic)
  int pooled_cells = 0;       ///< cells merged because their expectation was below the minimum
  double stray_samples = 0;   ///< samples that landed where the density integrates to 0
  bool stray_failure = false; ///< more stray samples than rounding explains: the density is wrong
  double level = 0;           ///< the (corrected) significance level it was judged at
  bool passed = false;        ///< p_value > level and no stray failure

  /// One line: statistic, dof, p-value, level and PASS/FAIL (and why it failed).
  std::string Summary() const;
};

/// Pearson's test of `observed` against `expected` counts (same length). Cells with an
/// expectation below `min_expected` are pooled into one cell (smallest first, and the pool is
/// topped up until it reaches the minimum), since the χ² approximation needs E >~ 5 per cell.
/// Observations in cells of zero expectation are "stray": beyond a fraction 1e-5 of
/// `sample_count` they fail the test outright. `level` is the per-test significance level.
Chi2Result PearsonChi2(const std::vector<double>& observed, const std::vector<double>& expected,
                       double sample_count, double min_expected, double level);

/// Integral of f(x, y) over [x0, x1] × [y0, y1] by nested adaptive Simpson quadrature
/// (Lyness 1969, "Notes on the adaptive Simpson quadrature routine"): each dimension halves its
/// interval until Simpson's rule on the halves agrees with the whole to within 15·eps, or
/// `max_depth` halvings. Template so that the hot integrand inlines.
template <typename F>
double AdaptiveSimpson2D(const F& f, double x0, double y0, double x1, double y1, double eps, int max_depth);

/// A histogram over nx × ny equal cells of [x0, x1] × [y0, y1], and its expected counts.
class Chi2Table {
 public:
  Chi2Table(int nx, int ny, double x0, double x1, double y0, double y1);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int cell_count() const { return nx_ * ny_; }
  /// The cell of (x, y), clamped to the table (points on the far edges belong to the last cell).
  int CellOf(double x, double y) const;
  /// Counts one sample in its cell. Points outside the domain count as stray.
  void Add(double x, double y);
  /// Adds another table's counts (same layout): per-thread tables merge into one.
  void Merge(const Chi2Table& other);
  /// Sets the expected count of every cell to sample_count · ∫cell density, where density(x, y)
  /// is per unit area of the table's coordinates. Cells are integrated in parallel, each to an
  /// absolute error of about 0.01 counts (far below the √E noise the test allows for).
  template <typename F>
  void IntegrateExpected(const F& density, double sample_count, int max_depth = 10);
  /// Runs PearsonChi2 on the table; stray samples include those outside the domain.
  Chi2Result Test(double sample_count, double min_expected, double level) const;

  const std::vector<double>& observed() const { return observed_; }
  const std::vector<double>& expected() const { return expected_; }
  std::vector<double>& mutable_expected() { return expected_; }

 private:
  int nx_, ny_;
  double x0_, x1_, y0_, y1_;
  std::vector<double> observed_, expected_;
  double outside_ = 0;
};

/// The spherical coordinates the direction tables use: (cos θ in [−1, 1], φ in [0, 2π)). On
/// them the solid-angle measure is dcos θ dφ, so a solid-angle pdf needs no Jacobian.
Vec2 DirectionToCosThetaPhi(Vec3 w);
/// The unit direction of (cos θ, φ).
Vec3 CosThetaPhiToDirection(double cos_theta, double phi);

// --- implementation of the templates ------------------------------------------------------

namespace chi2_detail {

template <typename G>
double Simpson1D(const G& g, double a, double b, double fa, double fm, double fb, double whole, double eps,
                 int depth) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = g(lm), frm = g(rm);
  const double h = (b - a) / 12.0;
  const double left = h * (fa + 4 * flm + fm), right = h * (fm + 4 * frm + fb);
  const double delta = left + right - whole;
  if (depth <= 0 || std::fabs(delta) <= 15 * eps) return left + right + delta / 15;  // Richardson step
  return Simpson1D(g, a, m, fa, flm, fm, left, 0.5 * eps, depth - 1) +
         Simpson1D(g, m, b, fm, frm, fb, right, 0.5 * eps, depth - 1);
}

template <typename G>
double AdaptiveSimpson1D(const G& g, double a, double b, double eps, int max_depth) {
  const double fa = g(a), fm = g(0.5 * (a + b)), fb = g(b);
  const double whole = (b - a) / 6.0 * (fa + 4 * fm + fb);
  return Simpson1D(g, a, b, fa, fm, fb, whole, eps, max_depth);
}

}  // namespace chi2_detail

template <typename F>
double AdaptiveSimpson2D(const F& f, double x0, double y0, double x1, double y1, double eps, int max_depth) {
  // The inner integrals' error adds up over the outer interval, so they get eps per unit x.
  const double inner_eps = eps / std::max(1e-300, x1 - x0);
  auto inner = [&](double x) {
    return chi2_detail::AdaptiveSimpson1D([&](double y) { return double(f(x, y)); }, y0, y1, inner_eps, max_depth);
  };
  return chi2_detail::AdaptiveSimpson1D(inner, x0, x1, eps, max_depth);
}

template <typename F>
void Chi2Table::IntegrateExpected(const F& density, double sample_count, int max_depth) {
  const double eps = 0.01 / std::max(1.0, sample_count);
  tbb::parallel_for(0, cell_count(), [&](int c) {
    const int i = c % nx_, j = c / nx_;
    // Edges as x0 + w·i/n, not x0 + i·(w/n): a density that jumps at a cell edge (the horizon
    // at cos θ = 0) must see the edge exactly, or a sliver of the next cell leaks in.
    const double ax = x0_ + (x1_ - x0_) * i / nx_, bx = x0_ + (x1_ - x0_) * (i + 1) / nx_;
    const double ay = y0_ + (y1_ - y0_) * j / ny_, by = y0_ + (y1_ - y0_) * (j + 1) / ny_;
    expected_[size_t(c)] = sample_count * AdaptiveSimpson2D(density, ax, ay, bx, by, eps, max_depth);
  });
}

}  // namespace lanes
