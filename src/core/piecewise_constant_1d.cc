#include "core/piecewise_constant_1d.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace lanes {

PiecewiseConstant1D::PiecewiseConstant1D(std::vector<float> values) : func_(std::move(values)) {
  LANES_CHECK(!func_.empty());
  const size_t n = func_.size();
  cdf_.resize(n + 1);
  cdf_[0] = 0.0;
  // Summed in double: an environment row or a mesh can have millions of cells, and a float
  // running sum would lose the small ones entirely.
  for (size_t i = 0; i < n; ++i) {
    LANES_CHECK(func_[i] >= 0.0f && std::isfinite(func_[i]));
    cdf_[i + 1] = cdf_[i] + double(func_[i]) / double(n);
  }
  integral_ = cdf_[n];
  if (integral_ > 0.0) {
    for (size_t i = 1; i < n; ++i) cdf_[i] /= integral_;
  } else {
    for (size_t i = 1; i < n; ++i) cdf_[i] = double(i) / double(n);
  }
  cdf_[n] = 1.0;
}

uint32_t PiecewiseConstant1D::FindCell(float u) const {
  // First cdf entry above u; since cdf_[n] = 1 > u the cell below it exists and has
  // cdf_[i] <= u < cdf_[i + 1], so its width (and value) is positive.
  const size_t upper = std::upper_bound(cdf_.begin(), cdf_.end(), double(u)) - cdf_.begin();
  return uint32_t(std::clamp<size_t>(upper, 1, func_.size()) - 1);
}

float PiecewiseConstant1D::CellPdf(uint32_t i) const {
  if (integral_ <= 0.0) return 1.0f;
  return float(double(func_[i]) / integral_);
}

uint32_t PiecewiseConstant1D::CellOf(float x) const {
  const float scaled = x * float(func_.size());
  if (!(scaled > 0.0f)) return 0;
  return uint32_t(std::min<double>(scaled, double(func_.size() - 1)));
}

float PiecewiseConstant1D::Pdf(float x) const {
  if (!(x >= 0.0f && x < 1.0f)) return 0.0f;
  return CellPdf(CellOf(x));
}

float PiecewiseConstant1D::SampleContinuous(float u, float* pdf, uint32_t* cell) const {
  const uint32_t i = FindCell(u);
  const double width = cdf_[i + 1] - cdf_[i];
  const double du = width > 0.0 ? (double(u) - cdf_[i]) / width : 0.0;
  // (i + du) / n can round up to 1 in float for the last cell; keep the result in [0, 1).
  const float x = std::min(float((double(i) + du) / double(func_.size())), std::nextafter(1.0f, 0.0f));
  if (pdf) *pdf = CellPdf(i);
  if (cell) *cell = i;
  return x;
}

uint32_t PiecewiseConstant1D::SampleDiscrete(float u, float* probability, float* u_remapped) const {
  const uint32_t i = FindCell(u);
  if (probability) *probability = CellProbability(i);
  if (u_remapped) {
    const double width = cdf_[i + 1] - cdf_[i];
    const double du = width > 0.0 ? (double(u) - cdf_[i]) / width : 0.0;
    *u_remapped = std::min(float(du), std::nextafter(1.0f, 0.0f));
  }
  return i;
}

}  // namespace lanes
