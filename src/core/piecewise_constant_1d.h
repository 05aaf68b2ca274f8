#pragma once
// A piecewise-constant density on [0, 1) and its inverse-CDF sampler: the building block of
// light selection by area and of environment-map importance sampling (Pharr, Jakob and
// Humphreys, "Physically Based Rendering", 3rd ed., section 13.3.1).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lanes {

/// The density proportional to n non-negative cell values f_i, cell i covering [i/n, (i+1)/n).
/// When every value is zero the density falls back to uniform, so it always integrates to 1
/// (a black environment then still has a valid, if useless, sampler).
class PiecewiseConstant1D {
 public:
  PiecewiseConstant1D() = default;
  /// values must be non-negative and finite, and not empty.
  explicit PiecewiseConstant1D(std::vector<float> values);

  size_t size() const { return func_.size(); }
  /// ∫ f over [0, 1), i.e. the mean of the cell values (0 for an all-zero function).
  double integral() const { return integral_; }

  /// A point in [0, 1) distributed by the density; *pdf (if given) receives its density and
  /// *cell (if given) the cell it lies in. Never lands in a zero-valued cell.
  float SampleContinuous(float u, float* pdf = nullptr, uint32_t* cell = nullptr) const;
  /// A cell chosen with probability f_i / Σ f, and u re-stretched to [0, 1) within the cell
  /// so the caller can reuse it.
  uint32_t SampleDiscrete(float u, float* probability = nullptr, float* u_remapped = nullptr) const;

  /// Density at x in [0, 1) (the value of its cell over the integral).
  float Pdf(float x) const;
  /// Density of cell i (per unit x, not its probability).
  float CellPdf(uint32_t i) const;
  /// Probability of SampleDiscrete returning i.
  float CellProbability(uint32_t i) const { return CellPdf(i) / float(size()); }
  /// The cell containing x (clamped to the range).
  uint32_t CellOf(float x) const;

 private:
  /// The cell with cdf_[i] <= u < cdf_[i + 1]; always one of non-zero width.
  uint32_t FindCell(float u) const;

  std::vector<float> func_;
  std::vector<double> cdf_;  // n + 1 entries, cdf_[0] = 0, cdf_[n] = 1
  double integral_ = 0.0;
};

}  // namespace lanes
