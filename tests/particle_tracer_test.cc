// The particle tracer (ptracer) against the path tracer on the diffuse Cornell box: the same
// image up to noise, block by block; the same bits for any thread count; max_depth and
// hide_emitters as Mitsuba defines them.
#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>

#include "render/assembly/scene_loader.h"
#include "render/integrators/particle_tracer.h"
#include "render/renderer.h"
#include "small_cornell.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::kSmallCornellHeight;
using testing::kSmallCornellWidth;
using testing::TempDir;

/// Per-channel means over blocks of 20 x 19 pixels (5 x 4 blocks), block-major.
std::vector<double> BlockMeans(const std::vector<float>& rgb) {
  std::vector<double> out(5 * 4 * 3, 0.0);
  for (int y = 0; y < kSmallCornellHeight; ++y)
    for (int x = 0; x < kSmallCornellWidth; ++x)
      for (int c = 0; c < 3; ++c)
        out[3 * ((y / 19) * 5 + x / 20) + c] += rgb[3 * (size_t(y) * kSmallCornellWidth + x) + c] / (20.0 * 19.0);
  return out;
}

/// The small Cornell box with a box filter, so that the path tracer's pixels and the
/// particle tracer's splats mean the same area.
Scene Cornell(const TempDir& dir) {
  Scene scene = LoadScene(testing::WriteSmallCornell(dir.path(), "path_mis"));
  scene.filter = ReconstructionFilter::Box();
  scene.BuildAccel();
  return scene;
}

RenderResult RenderWith(Scene* scene, std::unique_ptr<Integrator> integrator, int spp, uint64_t seed) {
  scene->integrator = std::move(integrator);
  RenderOptions options;
  options.spp = spp;
  options.seed = seed;
  return Render(*scene, options);
}

std::unique_ptr<Integrator> Ptracer(int max_depth = -1, bool hide_emitters = false) {
  ParticleTracerOptions o;
  o.max_depth = max_depth;
  o.hide_emitters = hide_emitters;
  return std::make_unique<ParticleTracer>(o);
}

TEST(ParticleTracer, AgreesWithThePathTracerOnTheCornellBox) {
  TempDir dir;
  Scene scene = Cornell(dir);
  RenderOptions options;
  options.spp = 64;
  options.seed = 1;
  const std::vector<float> path_rgb = Render(scene, options).rgb;
  const std::vector<float> particle_rgb = RenderWith(&scene, Ptracer(), 64, 1).rgb;
  // The whole image's mean per channel: at 64 spp both estimates are within a few tenths of
  // a percent of the truth.
  for (int c = 0; c < 3; ++c) {
    double a = 0, b = 0;
    for (size_t k = c; k < path_rgb.size(); k += 3) a += path_rgb[k], b += particle_rgb[k];
    EXPECT_NEAR(b / a, 1.0, 0.015) << "channel " << c;
  }
  // Blocks of 380 pixels: the walls, the blocks' faces, the light (seen directly: emitter
  // samples from the camera) and the shadows, each within the noise of 64 spp.
  const std::vector<double> path = BlockMeans(path_rgb), particles = BlockMeans(particle_rgb);
  for (size_t k = 0; k < path.size(); ++k)
    EXPECT_NEAR(particles[k], path[k], 0.05 * path[k] + 2e-4) << "block " << k / 3 << " channel " << k % 3;
}

TEST(ParticleTracer, SameBitsForAnyThreadCount) {
  TempDir dir;
  Scene scene = Cornell(dir);
  scene.integrator = Ptracer();
  RenderOptions options;
  options.spp = 8;
  options.seed = 4;
  RenderResult one, two;
  tbb::task_arena(1).execute([&] { one = Render(scene, options); });
  tbb::task_arena(2).execute([&] { two = Render(scene, options); });
  ASSERT_EQ(one.rgb.size(), two.rgb.size());
  EXPECT_EQ(std::memcmp(one.rgb.data(), two.rgb.data(), one.rgb.size() * sizeof(float)), 0);
  // A crop is the frame's pixels.
  options.crop = PixelWindow{30, 5, 70, 20};
  const RenderResult crop = Render(scene, options);
  for (int y = 5; y < 20; ++y)
    for (int x = 30; x < 70; ++x)
      ASSERT_EQ(crop.rgb[3 * (size_t(y - 5) * 40 + (x - 30))], one.rgb[3 * (size_t(y) * kSmallCornellWidth + x)]);
}

TEST(ParticleTracer, MaxDepthAndHideEmitters) {
  TempDir dir;
  Scene scene = Cornell(dir);
  // max_depth 1 is the emitters the camera sees: block 2 of the top row holds the light.
  const std::vector<float> seen = RenderWith(&scene, Ptracer(1), 4, 2).rgb;
  int lit = 0;
  for (int y = 0; y < kSmallCornellHeight; ++y)
    for (int x = 0; x < kSmallCornellWidth; ++x) {
      const float r = seen[3 * (size_t(y) * kSmallCornellWidth + x)];
      if (r == 0) continue;
      ++lit;
      EXPECT_TRUE(y < 19 && x >= 40 && x < 60) << x << "," << y;
    }
  EXPECT_GT(lit, 40);
  // ... and hidden, nothing is left.
  for (float v : RenderWith(&scene, Ptracer(1, true), 4, 2).rgb) ASSERT_EQ(v, 0.0f);
  // Hiding the emitters leaves the light's pixels with the light it reflects only.
  const double shown = BlockMeans(RenderWith(&scene, Ptracer(), 16, 2).rgb)[3 * 2];
  const double hidden = BlockMeans(RenderWith(&scene, Ptracer(-1, true), 16, 2).rgb)[3 * 2];
  EXPECT_GT(shown, 2.0);
  EXPECT_LT(hidden, 0.3);
  EXPECT_GT(hidden, 0.0);
}

}  // namespace
}  // namespace lanes
