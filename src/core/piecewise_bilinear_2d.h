#pragma once
// A density on [0, 1]² proportional to the bilinear interpolation of a grid of values: what
// Mitsuba 3's envmap samples by (its Hierarchical2D warp over luminance · sin θ). Sampled as
// the marginal over y (piecewise linear) and then x given y, whose cumulative sums are the
// same blend of the two neighbouring grid rows' sums, so no row is rebuilt per sample.

#include <vector>

#include "core/vec.h"

namespace lanes {

/// The density of the bilinear interpolant of a width × height grid of values, row-major,
/// grid point (i, j) at (i / (width − 1), j / (height − 1)).
class PiecewiseBilinear2D {
 public:
  PiecewiseBilinear2D() = default;
  /// values.size() must be width·height, width and height at least 2, values non-negative
  /// and finite. An all-zero grid gives a distribution with no mass (Sample's pdf is 0).
  PiecewiseBilinear2D(std::vector<float> values, int width, int height);

  /// A point of [0, 1]² and its density (per unit area of the square; 0 without mass).
  Vec2 Sample(Vec2 u, float* pdf) const;
  /// The density at a point of [0, 1]² (clamped into the square).
  float Pdf(Vec2 p) const;
  bool HasMass() const { return total_ > 0.0; }

 private:
  float Value(int i, int j) const { return values_[size_t(j) * width_ + i]; }

  int width_ = 0, height_ = 0;
  std::vector<float> values_;
  std::vector<double> row_cdf_;       // per grid row: width sums of (v_i + v_{i+1}) / 2, from 0
  std::vector<double> marginal_cdf_;  // height sums of the rows' totals' trapezoids, from 0
  double total_ = 0.0;                // ∫ over the square · (width − 1)(height − 1)
  float normalization_ = 0.0f;        // (width − 1)(height − 1) / total_
};

/// The s ∈ [0, 1] at which the integral from 0 of the linear density from a (at 0) to b (at 1)
/// reaches the fraction r ∈ [0, 1] of its whole.
float InvertLinearDensity(float a, float b, float r);

}  // namespace lanes
