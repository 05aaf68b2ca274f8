#pragma once
// A piecewise-constant density on [0, 1)², sampled as a marginal over rows times a conditional
// over the columns of the chosen row (PBRT 3rd ed., section 13.6.7): what importance-samples a
// lat-long environment map by its pixels.

#include <cstdint>
#include <vector>

#include "core/vec.h"
#include "core/piecewise_constant_1d.h"

namespace lanes {

/// The density proportional to a width × height grid of non-negative values, row-major with
/// row 0 at y ∈ [0, 1/height). x runs along a row (columns), y across rows.
class PiecewiseConstant2D {
 public:
  PiecewiseConstant2D() = default;
  /// values.size() must be width·height, both positive; values non-negative and finite.
  PiecewiseConstant2D(const std::vector<float>& values, int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }

  /// A point of [0, 1)² with *pdf its density (per unit area of the square) and *col, *row
  /// the cell it lies in (the caller looks the value up there, not from the rounded point).
  Vec2 Sample(Vec2 u, float* pdf, uint32_t* col, uint32_t* row) const;
  /// Density at a point of [0, 1)² (0 outside).
  float Pdf(Vec2 p) const;
  /// Density of cell (col, row).
  float CellPdf(uint32_t col, uint32_t row) const;

 private:
  int width_ = 0, height_ = 0;
  std::vector<PiecewiseConstant1D> rows_;  // conditional densities of x given the row
  PiecewiseConstant1D marginal_;           // density of the row, by the rows' integrals
};

}  // namespace lanes
