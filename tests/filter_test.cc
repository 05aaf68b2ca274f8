// Reconstruction filter weights against their formulas, and the film's normalisation.
#include <gtest/gtest.h>

#include <cmath>

#include "render/camera/film.h"
#include "render/camera/filter.h"
#include "render/camera/image_block.h"

namespace lanes {
namespace {

TEST(Filter, GaussianMatchesNoriFormula) {
  auto f = ReconstructionFilter::Gaussian();
  EXPECT_FLOAT_EQ(f.radius(), 2.0f);
  for (float x : {0.0f, 0.3f, -0.7f, 1.0f, 1.9f}) {
    const double s2 = 2 * 0.5 * 0.5;
    const double expected = std::max(0.0, std::exp(-x * x / s2) - std::exp(-4.0 / s2));
    EXPECT_NEAR(f.Eval(x), expected, 1e-6) << x;
  }
  EXPECT_EQ(f.Eval(2.01f), 0.0f);
}

TEST(Filter, BoxAndTent) {
  auto box = ReconstructionFilter::Box();
  EXPECT_FLOAT_EQ(box.radius(), 0.5f);
  EXPECT_EQ(box.Eval(0.49f), 1.0f);
  EXPECT_EQ(box.Eval(0.51f), 0.0f);
  auto tent = ReconstructionFilter::Tent();
  EXPECT_FLOAT_EQ(tent.radius(), 1.0f);
  EXPECT_FLOAT_EQ(tent.Eval(0.25f), 0.75f);
  EXPECT_FLOAT_EQ(tent.Eval(-0.5f), 0.5f);
  EXPECT_EQ(tent.Eval(1.5f), 0.0f);
}

TEST(Filter, MitchellMatchesCubic) {
  auto f = ReconstructionFilter::Mitchell();
  const double b = 1.0 / 3, c = 1.0 / 3;
  // At x = 0: (6 - 2B)/6; at |2x/r| = 1 (x = 1): (-B - 6C + 6B + 30C - 12B - 48C + 8B + 24C)/6 = (B)/6.
  EXPECT_NEAR(f.Eval(0.0f), (6 - 2 * b) / 6, 1e-6);
  EXPECT_NEAR(f.Eval(1.0f), (b) / 6, 1e-6);
  // x = 0.5: t = 0.5.
  const double t = 0.5;
  EXPECT_NEAR(f.Eval(0.5f), ((12 - 9 * b - 6 * c) * t * t * t + (-18 + 12 * b + 6 * c) * t * t + (6 - 2 * b)) / 6, 1e-6);
  // x = 1.5: t = 1.5, outer lobe is negative.
  const double u = 1.5;
  EXPECT_NEAR(f.Eval(1.5f), ((-b - 6 * c) * u * u * u + (6 * b + 30 * c) * u * u + (-12 * b - 48 * c) * u + (8 * b + 24 * c)) / 6, 1e-6);
  EXPECT_LT(f.Eval(1.5f), 0.0f);
  EXPECT_EQ(f.Eval(2.5f), 0.0f);
}

TEST(Filter, TabulatedCloseToExact) {
  for (auto f : {ReconstructionFilter::Gaussian(), ReconstructionFilter::Tent(), ReconstructionFilter::Mitchell()})
    for (float x = -2.0f; x <= 2.0f; x += 0.013f) EXPECT_NEAR(f.EvalTabulated(x), f.Eval(x), 5e-3f) << f.name() << " " << x;
}

TEST(Film, ConstantRadianceResolvesToItselfForEveryFilter) {
  // Σ w L / Σ w = L wherever any weight landed, including pixels fed by neighbouring tiles.
  for (auto f : {ReconstructionFilter::Gaussian(), ReconstructionFilter::Box(), ReconstructionFilter::Tent(),
                 ReconstructionFilter::Mitchell()}) {
    Film film(8, 4, 2, f);
    for (int b = 0; b < 2; ++b) {
      auto block = film.NewBlock(4 * b, 0, 4, 4);
      for (int y = 0; y < 4; ++y)
        for (int x = 4 * b; x < 4 * b + 4; ++x)
          for (int s = 0; s < 9; ++s) block->Put(Vec2(x + (s % 3 + 0.5f) / 3, y + (s / 3 + 0.5f) / 3), Vec3(0.25f, 0.5f, 2.0f));
      film.MergeInOrder(1 - b, std::move(block));  // out of order on purpose
    }
    std::vector<float> rgb = film.Resolve();
    for (size_t i = 0; i < rgb.size(); i += 3) {
      EXPECT_NEAR(rgb[i], 0.25f, 1e-5f) << f.name();
      EXPECT_NEAR(rgb[i + 1], 0.5f, 1e-5f) << f.name();
      EXPECT_NEAR(rgb[i + 2], 2.0f, 1e-5f) << f.name();
    }
  }
}

TEST(Film, BoxFilterSampleLandsInItsPixelOnly) {
  // The film and its blocks keep a pointer to the filter, so the filter must outlive them (a
  // temporary here was a stack-use-after-scope that ASan caught).
  const ReconstructionFilter box = ReconstructionFilter::Box();
  Film film(4, 4, 1, box);
  auto block = film.NewBlock(0, 0, 4, 4);
  block->Put(Vec2(2.3f, 1.7f), Vec3(1, 1, 1));
  film.MergeInOrder(0, std::move(block));
  std::vector<float> rgb = film.Resolve();
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) EXPECT_EQ(rgb[3 * (y * 4 + x)], (x == 2 && y == 1) ? 1.0f : 0.0f);
}

TEST(Film, ReusedBlockStartsEmptyAtItsNewTile) {
  const ReconstructionFilter box = ReconstructionFilter::Box();
  Film film(8, 4, 2, box);
  auto first = film.NewBlock(0, 0, 4, 4);
  first->Put(Vec2(1.5f, 1.5f), Vec3(1, 1, 1));
  const ImageBlock* storage = first.get();
  film.MergeInOrder(0, std::move(first));
  auto second = film.NewBlock(4, 0, 4, 4);
  EXPECT_EQ(second.get(), storage);  // the merged block's storage, not a fresh one
  EXPECT_EQ(second->x0(), 4);
  for (int y = 0; y < second->stored_height(); ++y)
    for (int x = 0; x < second->stored_width(); ++x)
      for (int c = 0; c < 4; ++c) EXPECT_EQ(second->Pixel(x, y)[c], 0.0f);
  second->Put(Vec2(5.5f, 2.5f), Vec3(2, 2, 2));
  film.MergeInOrder(1, std::move(second));
  const std::vector<float> rgb = film.Resolve();
  EXPECT_EQ(rgb[3 * (1 * 8 + 1)], 1.0f);
  EXPECT_EQ(rgb[3 * (2 * 8 + 5)], 2.0f);
  EXPECT_EQ(rgb[3 * (1 * 8 + 5)], 0.0f);
}

}  // namespace
}  // namespace lanes
