#include "core/piecewise_constant_2d.h"

#include "core/error.h"

namespace lanes {

PiecewiseConstant2D::PiecewiseConstant2D(const std::vector<float>& values, int width, int height)
    : width_(width), height_(height) {
  LANES_CHECK(width > 0 && height > 0 && values.size() == size_t(width) * size_t(height));
  rows_.reserve(height);
  std::vector<float> row_integrals(height);
  for (int r = 0; r < height; ++r) {
    rows_.emplace_back(std::vector<float>(values.begin() + size_t(r) * width, values.begin() + size_t(r + 1) * width));
    row_integrals[r] = float(rows_.back().integral());
  }
  marginal_ = PiecewiseConstant1D(std::move(row_integrals));
}

float PiecewiseConstant2D::CellPdf(uint32_t col, uint32_t row) const {
  // p(x, y) = p(y) · p(x | y); an all-zero row is never chosen, and an all-zero map is uniform
  // (each 1D density falls back to uniform on its own), so the product stays normalised.
  return marginal_.CellPdf(row) * rows_[row].CellPdf(col);
}

Vec2 PiecewiseConstant2D::Sample(Vec2 u, float* pdf, uint32_t* col, uint32_t* row) const {
  float pdf_y = 0.0f, pdf_x = 0.0f;
  uint32_t r = 0, c = 0;
  const float y = marginal_.SampleContinuous(u.y, &pdf_y, &r);
  const float x = rows_[r].SampleContinuous(u.x, &pdf_x, &c);
  *pdf = pdf_x * pdf_y;
  *col = c;
  *row = r;
  return {x, y};
}

float PiecewiseConstant2D::Pdf(Vec2 p) const {
  if (!(p.x >= 0.0f && p.x < 1.0f && p.y >= 0.0f && p.y < 1.0f)) return 0.0f;
  const uint32_t r = marginal_.CellOf(p.y);
  return CellPdf(rows_[r].CellOf(p.x), r);
}

}  // namespace lanes
