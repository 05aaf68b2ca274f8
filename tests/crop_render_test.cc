// RenderOptions::crop: a crop's pixels, and its AOVs, are bit for bit those of the whole
// frame's render, also where the filter reaches into tiles outside the crop.
#include <gtest/gtest.h>

#include <cstring>

#include "render/assembly/scene_loader.h"
#include "render/renderer.h"
#include "small_cornell.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::kSmallCornellHeight;
using testing::kSmallCornellWidth;
using testing::TempDir;

/// Counts the pixels of `window` whose `channels` floats differ in any bit between the crop's
/// buffer and the full frame's.
int DifferingPixels(const std::vector<float>& crop, const std::vector<float>& full, const PixelWindow& window,
                    int frame_width, int channels) {
  EXPECT_EQ(crop.size(), size_t(window.width()) * window.height() * channels);
  int differing = 0;
  for (int y = window.y0; y < window.y1; ++y)
    for (int x = window.x0; x < window.x1; ++x) {
      const float* a = &crop[(size_t(y - window.y0) * window.width() + (x - window.x0)) * channels];
      const float* b = &full[(size_t(y) * frame_width + x) * channels];
      if (std::memcmp(a, b, channels * sizeof(float)) != 0) ++differing;
    }
  return differing;
}

void ExpectCropsMatchFullFrame(const std::string& integrator) {
  TempDir dir;
  Scene scene = LoadScene(testing::WriteSmallCornell(dir.path(), integrator));
  scene.BuildAccel();
  RenderOptions options;
  options.seed = 11;
  options.aovs.albedo = options.aovs.normal = options.aovs.depth = true;
  const RenderResult full = Render(scene, options);
  ASSERT_EQ(full.width, kSmallCornellWidth);
  ASSERT_EQ(full.rgb.size(), size_t(3) * kSmallCornellWidth * kSmallCornellHeight);
  // Uneven crops, none on the 32-pixel tile grid; one a single pixel, one a single column.
  const PixelWindow crops[] = {{0, 0, 37, 45}, {37, 0, 100, 45}, {5, 50, 61, 76}, {63, 33, 64, 70}, {50, 40, 51, 41}};
  for (const PixelWindow& crop : crops) {
    SCOPED_TRACE(std::to_string(crop.x0) + "," + std::to_string(crop.y0) + "," + std::to_string(crop.x1) + "," +
                 std::to_string(crop.y1));
    options.crop = crop;
    const RenderResult part = Render(scene, options);
    EXPECT_EQ(part.window, crop);
    EXPECT_EQ(part.width, full.width);
    EXPECT_EQ(part.height, full.height);
    EXPECT_EQ(DifferingPixels(part.rgb, full.rgb, crop, full.width, 3), 0);
    EXPECT_EQ(DifferingPixels(part.albedo, full.albedo, crop, full.width, 3), 0);
    EXPECT_EQ(DifferingPixels(part.normal, full.normal, crop, full.width, 3), 0);
    EXPECT_EQ(DifferingPixels(part.depth, full.depth, crop, full.width, 1), 0);
  }
  // The comparison can fail: another seed changes the pixels.
  options.crop = crops[0];
  options.seed = 12;
  EXPECT_GT(DifferingPixels(Render(scene, options).rgb, full.rgb, crops[0], full.width, 3), 0);
}

TEST(CropRender, PathTracerCropsAreTheFullFramesPixels) { ExpectCropsMatchFullFrame("path_mis"); }

TEST(CropRender, AmbientOcclusionCropsAreTheFullFramesPixels) { ExpectCropsMatchFullFrame("ao"); }

TEST(CropRender, CropOutsideTheFrameIsRefused) {
  TempDir dir;
  Scene scene = LoadScene(testing::WriteSmallCornell(dir.path()));
  scene.BuildAccel();
  RenderOptions options;
  options.crop = {90, 0, 101, 10};
  EXPECT_THROW(Render(scene, options), Error);
}

}  // namespace
}  // namespace lanes
