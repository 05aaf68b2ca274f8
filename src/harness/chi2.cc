#include "harness/chi2.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "core/error.h"
#include "harness/statistics.h"

namespace lanes {

std::string Chi2Result::Summary() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "chi2 = %.4g, dof = %d, p-value = %.4g (level %.4g, %d cells pooled): %s", statistic,
                dof, p_value, level, pooled_cells, passed ? "PASS" : "FAIL");
  std::string s = buf;
  if (stray_failure) {
    std::snprintf(buf, sizeof buf, " (%.0f samples where the density is 0)", stray_samples);
    s += buf;
  }
  return s;
}

Chi2Result PearsonChi2(const std::vector<double>& observed, const std::vector<double>& expected,
                       double sample_count, double min_expected, double level) {
  LANES_CHECK(observed.size() == expected.size());
  std::vector<size_t> order(observed.size());
  std::iota(order.begin(), order.end(), size_t(0));
  // Smallest expectations first: they are the ones to pool, and in a fixed order the result
  // does not depend on the cell layout.
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });

  Chi2Result r;
  r.level = level;
  double pooled_obs = 0, pooled_exp = 0;
  int cells = 0;
  for (size_t idx : order) {
    const double o = observed[idx], e = expected[idx];
    if (!(e > 0)) {
      r.stray_samples += o;
      continue;
    }
    if (e < min_expected || (pooled_exp > 0 && pooled_exp < min_expected)) {
      pooled_obs += o;
      pooled_exp += e;
      ++r.pooled_cells;
      continue;
    }
    r.statistic += (o - e) * (o - e) / e;
    ++cells;
  }
  if (pooled_exp > 0) {
    r.statistic += (pooled_obs - pooled_exp) * (pooled_obs - pooled_exp) / pooled_exp;
    ++cells;
  }
  // A few samples may land where the integrated density rounds to 0 (a cell touching the edge
  // of the support); many mean the sampler goes where its density says it cannot.
  r.stray_failure = r.stray_samples > 1e-5 * sample_count;
  r.dof = cells - 1;
  r.p_value = r.dof > 0 ? Chi2SurvivalFunction(r.statistic, r.dof) : 1.0;
  r.passed = !r.stray_failure && r.p_value > level;
  return r;
}

Chi2Table::Chi2Table(int nx, int ny, double x0, double x1, double y0, double y1)
    : nx_(nx), ny_(ny), x0_(x0), x1_(x1), y0_(y0), y1_(y1), observed_(size_t(nx) * ny, 0.0),
      expected_(size_t(nx) * ny, 0.0) {
  LANES_CHECK(nx > 0 && ny > 0 && x1 > x0 && y1 > y0);
}

int Chi2Table::CellOf(double x, double y) const {
  const int i = std::clamp(int(std::floor((x - x0_) / (x1_ - x0_) * nx_)), 0, nx_ - 1);
  const int j = std::clamp(int(std::floor((y - y0_) / (y1_ - y0_) * ny_)), 0, ny_ - 1);
  return j * nx_ + i;
}

void Chi2Table::Add(double x, double y) {
  if (!(x >= x0_ && x <= x1_ && y >= y0_ && y <= y1_)) {
    outside_ += 1;
    return;
  }
  observed_[size_t(CellOf(x, y))] += 1;
}

void Chi2Table::Merge(const Chi2Table& other) {
  LANES_CHECK(other.nx_ == nx_ && other.ny_ == ny_);
  for (size_t i = 0; i < observed_.size(); ++i) observed_[i] += other.observed_[i];
  outside_ += other.outside_;
}

Chi2Result Chi2Table::Test(double sample_count, double min_expected, double level) const {
  Chi2Result r = PearsonChi2(observed_, expected_, sample_count, min_expected, level);
  if (outside_ > 0) {
    // Outside the domain the density must be 0 by construction of the table.
    r.stray_samples += outside_;
    r.stray_failure = r.stray_samples > 1e-5 * sample_count;
    r.passed = r.passed && !r.stray_failure;
  }
  return r;
}

Vec2 DirectionToCosThetaPhi(Vec3 w) {
  float phi = std::atan2(w.y, w.x);
  if (phi < 0) phi += 2.0f * kPi;
  return {std::clamp(w.z, -1.0f, 1.0f), phi};
}

Vec3 CosThetaPhiToDirection(double cos_theta, double phi) {
  const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
  return Vec3(float(sin_theta * std::cos(phi)), float(sin_theta * std::sin(phi)), float(cos_theta));
}

}  // namespace lanes
