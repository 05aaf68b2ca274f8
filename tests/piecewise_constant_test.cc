// Piecewise-constant distributions: samples follow the cell values, densities integrate to 1,
// and zero cells are never drawn.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "core/piecewise_constant_1d.h"
#include "core/piecewise_constant_2d.h"

namespace lanes {
namespace {

TEST(PiecewiseConstant1D, SamplesFollowTheValues) {
  const std::vector<float> values = {1, 0, 3, 0.5f, 0, 2};
  const PiecewiseConstant1D d(values);
  EXPECT_NEAR(d.integral(), 6.5 / 6.0, 1e-9);
  double pdf_integral = 0;
  for (int i = 0; i < 6000; ++i) pdf_integral += d.Pdf((i + 0.5f) / 6000.0f) / 6000.0;
  EXPECT_NEAR(pdf_integral, 1.0, 1e-6);
  Pcg32 rng(1, 1);
  const int n = 65000;
  std::vector<int> counts(values.size(), 0);
  for (int i = 0; i < n; ++i) {
    float pdf = 0;
    uint32_t cell = 0;
    const float x = d.SampleContinuous(rng.NextFloat(), &pdf, &cell);
    ASSERT_GE(x, 0.0f);
    ASSERT_LT(x, 1.0f);
    ASSERT_EQ(cell, d.CellOf(x));
    ASSERT_FLOAT_EQ(pdf, d.Pdf(x));
    ++counts[cell];
  }
  for (size_t i = 0; i < values.size(); ++i) {
    const double p = values[i] / 6.5, e = n * p;
    if (p == 0) {
      EXPECT_EQ(counts[i], 0);
    } else {
      EXPECT_NEAR(counts[i], e, 5 * std::sqrt(e * (1 - p))) << i;  // binomial, 5σ
    }
  }
  float prob = 0, remapped = 0;
  EXPECT_EQ(d.SampleDiscrete(0.999f, &prob, &remapped), 5u);
  EXPECT_NEAR(prob, 2 / 6.5f, 1e-6f);
  EXPECT_GE(remapped, 0.0f);
  EXPECT_LT(remapped, 1.0f);
  EXPECT_EQ(d.SampleDiscrete(0.0f), 0u);
  EXPECT_LT(d.SampleContinuous(std::nextafter(1.0f, 0.0f)), 1.0f);
}

TEST(PiecewiseConstant1D, AllZeroIsUniform) {
  const PiecewiseConstant1D d(std::vector<float>(4, 0.0f));
  EXPECT_EQ(d.Pdf(0.3f), 1.0f);
  EXPECT_EQ(d.SampleDiscrete(0.6f), 2u);
}

TEST(PiecewiseConstant2D, DensityMatchesTheGridAndSamples) {
  const int w = 5, h = 3;
  std::vector<float> values(w * h);
  for (int i = 0; i < w * h; ++i) values[i] = float((i * 7) % 5);  // includes zeros
  const PiecewiseConstant2D d(values, w, h);
  double sum = 0;
  for (float v : values) sum += v;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      EXPECT_NEAR(d.Pdf(Vec2((c + 0.5f) / w, (r + 0.5f) / h)), values[r * w + c] * w * h / sum, 1e-5);
  EXPECT_EQ(d.Pdf(Vec2(1.0f, 0.5f)), 0.0f);
  Pcg32 rng(2, 2);
  std::vector<int> counts(w * h, 0);
  const int n = 60000;
  for (int i = 0; i < n; ++i) {
    float pdf = 0;
    uint32_t c = 0, r = 0;
    const Vec2 p = d.Sample(Vec2(rng.NextFloat(), rng.NextFloat()), &pdf, &c, &r);
    ASSERT_EQ(c, std::min(uint32_t(p.x * w), uint32_t(w - 1)));
    ASSERT_EQ(r, std::min(uint32_t(p.y * h), uint32_t(h - 1)));
    ASSERT_NEAR(pdf, d.CellPdf(c, r), 1e-6f * pdf);
    ++counts[r * w + c];
  }
  for (int i = 0; i < w * h; ++i) {
    const double p = values[i] / sum, e = n * p;
    EXPECT_NEAR(counts[i], e, 5 * std::sqrt(e * (1 - p)) + (p == 0 ? 0 : 1)) << i;
  }
}

}  // namespace
}  // namespace lanes
