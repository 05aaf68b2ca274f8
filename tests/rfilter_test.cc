// Mitsuba 3's reconstruction filters (box and tent radii, the 4-sigma gaussian, mitchell,
// lanczos) against their closed forms and integrals, and negative lobes through the film.
#include <gtest/gtest.h>

#include <cmath>

#include "render/camera/film.h"
#include "render/camera/filter.h"
#include "render/camera/image_block.h"

namespace lanes {
namespace {

constexpr double kPiD = 3.14159265358979323846;

/// ∫ f over [−radius, radius] by the midpoint rule, from Eval or the film's table.
double Integral(const ReconstructionFilter& f, bool tabulated) {
  const int n = 200000;
  const double r = f.radius(), h = 2 * r / n;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const float x = float(-r + (i + 0.5) * h);
    sum += tabulated ? f.EvalTabulated(x) : f.Eval(x);
  }
  return sum * h;
}

TEST(Rfilter, ClosedFormsAndIntegrals) {
  // box: 1 on [−r, r], ∫ = 2r. tent: 1 − |x|/r, ∫ = r.
  for (float r : {0.5f, 1.5f}) {
    const auto box = ReconstructionFilter::Box(r);
    EXPECT_EQ(box.Eval(0.99f * r), 1.0f);
    EXPECT_EQ(box.Eval(1.01f * r), 0.0f);
    EXPECT_NEAR(Integral(box, false), 2 * r, 1e-4);
  }
  for (float r : {1.0f, 2.5f}) {
    const auto tent = ReconstructionFilter::Tent(r);
    EXPECT_FLOAT_EQ(tent.Eval(0.25f * r), 0.75f);
    EXPECT_NEAR(Integral(tent, false), r, 1e-4);
  }
  // Mitsuba's gaussian: radius 4σ, exp(−x²/2σ²) − exp(−8); ∫ = √(2π)σ·erf(2√2) − 8σ·exp(−8).
  for (float sigma : {0.5f, 0.3f}) {
    const auto g = ReconstructionFilter::MitsubaGaussian(sigma);
    EXPECT_FLOAT_EQ(g.radius(), 4 * sigma);
    EXPECT_NEAR(g.Eval(sigma), std::exp(-0.5) - std::exp(-8.0), 1e-6);
    const double want = std::sqrt(2 * kPiD) * sigma * std::erf(2 * std::sqrt(2.0)) - 8 * sigma * std::exp(-8.0);
    EXPECT_NEAR(Integral(g, false), want, 1e-5);
  }
  // Mitchell–Netravali's cubic (radius 2, any B, C) integrates to 1: it reproduces constants.
  for (auto [b, c] : {std::pair{1.0f / 3, 1.0f / 3}, std::pair{0.0f, 0.5f}, std::pair{1.0f, 0.0f}})
    EXPECT_NEAR(Integral(ReconstructionFilter::Mitchell(2.0f, b, c), false), 1.0, 1e-5) << b << " " << c;
  // lanczos: sinc(x)·sinc(x/a) with sinc(x) = sin(πx)/(πx), radius a.
  for (int lobes : {2, 3}) {
    const auto l = ReconstructionFilter::Lanczos(lobes);
    EXPECT_FLOAT_EQ(l.radius(), float(lobes));
    EXPECT_EQ(l.Eval(0.0f), 1.0f);
    for (double x : {0.3, -0.9, 1.5, 2.2}) {
      if (std::fabs(x) >= lobes) continue;
      const double px = kPiD * x, want = std::sin(px) / px * std::sin(px / lobes) / (px / lobes);
      EXPECT_NEAR(l.Eval(float(x)), want, 2e-6) << lobes << " " << x;
    }
    EXPECT_LT(l.Eval(1.5f), 0.0f);  // a negative lobe
    EXPECT_EQ(l.Eval(lobes + 0.01f), 0.0f);
  }
  // Nori's filters are untouched: tent radius 1 is 1 − |x|, the gaussian keeps its radius 2.
  EXPECT_EQ(ReconstructionFilter::Tent().Eval(0.3f), 1.0f - 0.3f);
  EXPECT_FLOAT_EQ(ReconstructionFilter::Gaussian().radius(), 2.0f);
}

TEST(Rfilter, TablesStayCloseAndNormaliseToUnitIntegral) {
  const ReconstructionFilter filters[] = {
      ReconstructionFilter::Lanczos(), ReconstructionFilter::Lanczos(2), ReconstructionFilter::MitsubaGaussian(),
      ReconstructionFilter::Tent(2.5f), ReconstructionFilter::Mitchell(2.0f, 0.0f, 0.5f)};
  for (const ReconstructionFilter& f : filters) {
    const float tol = f.kind() == ReconstructionFilter::Kind::kLanczos ? 1e-2f : 5e-3f;
    for (float x = -f.radius(); x <= f.radius(); x += 0.0071f)
      ASSERT_NEAR(f.EvalTabulated(x), f.Eval(x), tol) << f.name() << " " << x;
    // The weights the film uses, divided by their integral, integrate to 1, as the exact
    // filter's do: the table moves the normalisation by less than a percent.
    const double exact = Integral(f, false), table = Integral(f, true);
    EXPECT_NEAR(table / exact, 1.0, 1e-2) << f.name();
  }
}

TEST(Rfilter, NegativeLobesResolveConstantsAndSplatInBatches) {
  // Σ w·L / Σ w with lanczos and mitchell weights: a constant image stays constant, even
  // though some weights are negative, on the scalar and the batch splat alike.
  for (const auto& f : {ReconstructionFilter::Lanczos(), ReconstructionFilter::Lanczos(2),
                        ReconstructionFilter::Mitchell(2.0f, 0.0f, 0.5f)}) {
    Film film(12, 8, 2, f);
    for (int b = 0; b < 2; ++b) {
      auto block = film.NewBlock(6 * b, 0, 6, 8);
      std::vector<Vec2> pos;
      std::vector<Vec3> rad;
      for (int y = 0; y < 8; ++y)
        for (int x = 6 * b; x < 6 * b + 6; ++x)
          for (int s = 0; s < 16; ++s) {
            pos.push_back(Vec2(x + (s % 4 + 0.5f) / 4, y + (s / 4 + 0.5f) / 4));
            rad.push_back(Vec3(0.25f, 1.0f, 3.0f));
          }
      if (b == 0) {
        block->PutBatch(pos, rad);
      } else {
        for (size_t i = 0; i < pos.size(); ++i) block->Put(pos[i], rad[i]);
      }
      film.MergeInOrder(b, std::move(block));
    }
    const std::vector<float> rgb = film.Resolve();
    for (size_t i = 0; i < rgb.size(); i += 3) {
      ASSERT_NEAR(rgb[i], 0.25f, 1e-5f) << f.name() << " pixel " << i / 3;
      ASSERT_NEAR(rgb[i + 1], 1.0f, 1e-5f) << f.name();
      ASSERT_NEAR(rgb[i + 2], 3.0f, 1e-5f) << f.name();
    }
  }
}

}  // namespace
}  // namespace lanes
