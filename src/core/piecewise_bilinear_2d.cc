#include "core/piecewise_bilinear_2d.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace lanes {

float InvertLinearDensity(float a, float b, float r) {
  // a·s + (b − a)·s²/2 = r·(a + b)/2, solved in the form that does not cancel when a ≈ b.
  const double den = double(a) + std::sqrt(std::fmax(0.0, double(a) * a + (double(b) * b - double(a) * a) * r));
  if (!(den > 0.0)) return r;
  return float(std::clamp(double(r) * (double(a) + b) / den, 0.0, 1.0));
}

PiecewiseBilinear2D::PiecewiseBilinear2D(std::vector<float> values, int width, int height)
    : width_(width), height_(height), values_(std::move(values)) {
  LANES_CHECK(width >= 2 && height >= 2 && values_.size() == size_t(width) * height);
  row_cdf_.assign(size_t(width) * height, 0.0);
  for (int j = 0; j < height; ++j) {
    double* cdf = &row_cdf_[size_t(j) * width];
    for (int i = 0; i + 1 < width; ++i) cdf[i + 1] = cdf[i] + 0.5 * (double(Value(i, j)) + Value(i + 1, j));
  }
  marginal_cdf_.assign(size_t(height), 0.0);
  for (int j = 0; j + 1 < height; ++j) {
    const double r0 = row_cdf_[size_t(j) * width + width - 1], r1 = row_cdf_[size_t(j + 1) * width + width - 1];
    marginal_cdf_[j + 1] = marginal_cdf_[j] + 0.5 * (r0 + r1);
  }
  total_ = marginal_cdf_.back();
  if (total_ > 0.0) normalization_ = float(double(width - 1) * (height - 1) / total_);
}

Vec2 PiecewiseBilinear2D::Sample(Vec2 u, float* pdf) const {
  *pdf = 0.0f;
  if (!(total_ > 0.0)) return u;
  const int w = width_, h = height_;
  // The row of cells: the first whose cumulative mass passes the target (so empty rows of
  // cells, with equal sums on both sides, are never chosen).
  const double target_y = std::clamp(double(u.y), 0.0, 1.0) * total_;
  int j = int(std::upper_bound(marginal_cdf_.begin() + 1, marginal_cdf_.end(), target_y) - marginal_cdf_.begin()) - 1;
  j = std::clamp(j, 0, h - 2);
  while (j > 0 && !(marginal_cdf_[j + 1] > marginal_cdf_[j])) --j;  // u.y = 1 lands past the last full row
  const double* cdf0 = &row_cdf_[size_t(j) * w];
  const double* cdf1 = &row_cdf_[size_t(j + 1) * w];
  const double row_mass = marginal_cdf_[j + 1] - marginal_cdf_[j];
  const float t = InvertLinearDensity(float(cdf0[w - 1]), float(cdf1[w - 1]),
                                      float(std::clamp((target_y - marginal_cdf_[j]) / row_mass, 0.0, 1.0)));
  // x given y: the conditional's cumulative sums are (1 − t)·row j's + t·row j+1's.
  const auto blended = [&](int i) { return (1.0 - t) * cdf0[i] + double(t) * cdf1[i]; };
  const double target_x = std::clamp(double(u.x), 0.0, 1.0) * blended(w - 1);
  int lo = 0, hi = w - 2;  // the cell i with blended(i) <= target < blended(i + 1)
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (blended(mid) <= target_x) lo = mid;
    else hi = mid - 1;
  }
  int i = lo;
  while (i > 0 && !(blended(i + 1) > blended(i))) --i;
  const float a = (1.0f - t) * Value(i, j) + t * Value(i, j + 1);
  const float b = (1.0f - t) * Value(i + 1, j) + t * Value(i + 1, j + 1);
  const double cell_mass = blended(i + 1) - blended(i);
  const float r = cell_mass > 0.0 ? float(std::clamp((target_x - blended(i)) / cell_mass, 0.0, 1.0)) : 0.5f;
  const float s = InvertLinearDensity(a, b, r);
  *pdf = ((1.0f - s) * a + s * b) * normalization_;
  return {std::min((float(i) + s) / float(w - 1), 1.0f), std::min((float(j) + t) / float(h - 1), 1.0f)};
}

float PiecewiseBilinear2D::Pdf(Vec2 p) const {
  if (!(total_ > 0.0)) return 0.0f;
  const float x = std::clamp(p.x, 0.0f, 1.0f) * float(width_ - 1), y = std::clamp(p.y, 0.0f, 1.0f) * float(height_ - 1);
  const int i = std::min(int(x), width_ - 2), j = std::min(int(y), height_ - 2);
  const float fx = x - float(i), fy = y - float(j);
  const float v0 = (1.0f - fx) * Value(i, j) + fx * Value(i + 1, j);
  const float v1 = (1.0f - fx) * Value(i, j + 1) + fx * Value(i + 1, j + 1);
  return ((1.0f - fy) * v0 + fy * v1) * normalization_;
}

}  // namespace lanes
