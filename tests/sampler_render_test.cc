// The samplers in renders: every kind gives the same image for any thread count and crop,
// renders without bias (Student's t against the analytic answer and against the independent
// sampler), and is picked by the scene's <sampler> or `lanes render --sampler`.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>

#include "analytic_scenes.h"
#include "core/error.h"
#include "harness/statistics.h"
#include "render/assembly/scene.h"
#include "render/assembly/scene_loader.h"
#include "render/renderer.h"
#include "small_cornell.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::AreaLightScene;
using testing::TempDir;
using testing::WriteFile;

constexpr SamplerKind kAllKinds[] = {SamplerKind::kIndependent, SamplerKind::kStratified, SamplerKind::kMultijitter,
                                     SamplerKind::kOrthogonal,  SamplerKind::kLdsampler,  SamplerKind::kZSobol};

RenderResult RenderWith(Scene& scene, SamplerKind kind, int spp, int threads, PixelWindow crop = {}) {
  tbb::task_arena arena(threads);
  RenderResult result;
  arena.execute([&] {
    if (!scene.accel) scene.BuildAccel();
    RenderOptions options;
    options.spp = spp;
    options.seed = 11;
    options.sampler = kind;
    options.crop = crop;
    result = Render(scene, options);
  });
  return result;
}

TEST(SamplerRender, ImagesDoNotDependOnThreadsOrCrops) {
  TempDir dir;
  Scene scene = LoadScene(testing::WriteSmallCornell(dir.path()));
  const PixelWindow crop{37, 20, 71, 50};
  for (SamplerKind kind : kAllKinds) {
    const RenderResult one = RenderWith(scene, kind, 4, 1), two = RenderWith(scene, kind, 4, 2);
    ASSERT_EQ(one.rgb.size(), two.rgb.size());
    EXPECT_EQ(std::memcmp(one.rgb.data(), two.rgb.data(), one.rgb.size() * sizeof(float)), 0) << SamplerKindName(kind);
    const RenderResult part = RenderWith(scene, kind, 4, 2, crop);
    ASSERT_EQ(part.rgb.size(), size_t(3 * crop.width() * crop.height()));
    bool same = true;
    for (int y = crop.y0; y < crop.y1; ++y)
      for (int x = crop.x0; x < crop.x1; ++x)
        for (int c = 0; c < 3; ++c)
          same &= part.rgb[3 * (size_t(y - crop.y0) * crop.width() + (x - crop.x0)) + c] ==
                  one.rgb[3 * (size_t(y) * one.width + x) + c];
    EXPECT_TRUE(same) << SamplerKindName(kind) << ": the crop's pixels differ from the frame's";
  }
}

/// The square-light scene box-filtered at side x side pixels, so each pixel is the mean of
/// its own samples, with each pixel's analytic value.
struct BoxFilteredAreaLight {
  static constexpr int kSide = 32;
  TempDir dir;
  std::vector<double> expected;
  Scene scene;
  BoxFilteredAreaLight() {
    const AreaLightScene s;
    s.Write(dir);
    WriteFile(dir.File("scene.xml"), "<scene>" + s.BoxFilteredBody("path_mis", kSide) + "</scene>");
    expected = s.PixelMeans(kSide);
    scene = LoadScene(dir.File("scene.xml"));
  }
  RunningStats Residuals(SamplerKind kind) {
    const RenderResult image = RenderWith(scene, kind, 16, 2);
    EXPECT_EQ(image.rgb.size(), 3 * expected.size());
    return testing::LuminanceResiduals(image.rgb, expected);
  }
};

TEST(SamplerRender, EverySamplerRendersWithoutBias) {
  // The residuals against each pixel's analytic value must average to zero (Student's t with
  // their own variance), and each sampler's must agree with the independent sampler's
  // (Welch's t on the two images' residuals).
  BoxFilteredAreaLight box;
  const double level = SidakLevel(0.01, 2 * int(std::size(kAllKinds)));
  const RunningStats independent = box.Residuals(SamplerKind::kIndependent);
  for (SamplerKind kind : kAllKinds) {
    const RunningStats residual = kind == SamplerKind::kIndependent ? independent : box.Residuals(kind);
    const double n = double(residual.count);
    const double t = std::fabs(residual.mean) / std::sqrt(residual.Variance() / n);
    EXPECT_GT(StudentTTwoSidedPValue(t, n - 1), level) << SamplerKindName(kind) << ": mean residual " << residual.mean;
    if (kind == SamplerKind::kIndependent) continue;
    const double se = std::sqrt(residual.Variance() / n + independent.Variance() / n);
    EXPECT_GT(StudentTTwoSidedPValue(std::fabs(residual.mean - independent.mean) / se, 2 * n - 2), level)
        << SamplerKindName(kind) << " against independent: " << residual.mean << " vs " << independent.mean;
  }
}

TEST(SamplerRender, SpreadsAreSmallerThanIndependent) {
  // The point of the stratified kinds: on the same scene and spp their pixels scatter less
  // around the answer than the independent sampler's (mean squared residual).
  BoxFilteredAreaLight box;
  const auto mse = [&](SamplerKind kind) {
    const RunningStats r = box.Residuals(kind);
    return r.Variance() + r.mean * r.mean;
  };
  const double independent = mse(SamplerKind::kIndependent);
  for (SamplerKind kind : {SamplerKind::kStratified, SamplerKind::kMultijitter, SamplerKind::kLdsampler, SamplerKind::kZSobol})
    EXPECT_LT(mse(kind), independent) << SamplerKindName(kind);
}

TEST(SamplerRender, SceneSamplerTypesLoad) {
  TempDir dir;
  WriteFile(dir.File("quad.obj"), testing::kQuadObj);
  const std::string camera = R"(<camera type="perspective"><integer name="width" value="8"/><integer name="height" value="6"/></camera>)";
  for (SamplerKind kind : kAllKinds) {
    WriteFile(dir.File("scene.xml"), std::string("<scene><integrator type=\"normals\"/>") + camera + "<sampler type=\"" +
                                         SamplerKindName(kind) + "\"><integer name=\"sampleCount\" value=\"9\"/></sampler></scene>");
    const Scene scene = LoadScene(dir.File("scene.xml"));
    EXPECT_EQ(scene.sampler.kind, kind);
    EXPECT_EQ(scene.sampler.sample_count, 9);
  }
  WriteFile(dir.File("scene.xml"), "<scene><integrator type=\"normals\"/>" + camera + "</scene>");
  EXPECT_EQ(LoadScene(dir.File("scene.xml")).sampler.kind, SamplerKind::kIndependent);  // Nori's default
  WriteFile(dir.File("scene.xml"), "<scene><integrator type=\"normals\"/>" + camera + "\n<sampler type=\"halton\"/></scene>");
  testing::ExpectErrorWith([&] { LoadScene(dir.File("scene.xml")); }, dir.File("scene.xml") + ":2", "zsobol");
}

TEST(SamplerRender, RoundedCountIsWhatRenders) {
  TempDir dir;
  Scene scene = LoadScene(testing::WriteSmallCornell(dir.path(), "ao"));
  EXPECT_EQ(RenderWith(scene, SamplerKind::kStratified, 5, 2).spp, 9);
  EXPECT_EQ(RenderWith(scene, SamplerKind::kIndependent, 5, 2).spp, 5);
}

TEST(SamplerRender, CommandLineOverridesTheScenesSampler) {
  TempDir dir;
  const std::string scene = testing::WriteSmallCornell(dir.path(), "ao");
  const auto run = [&](const std::string& extra) {
    return testing::RunLanesBinary("render '" + scene + "' --quiet --spp 4 --stats-json '" + dir.File("s.json") + "' -o '" +
                                   dir.File("out.exr") + "' " + extra);
  };
  ASSERT_EQ(run("--sampler zsobol").status, 0);
  EXPECT_NE(testing::ReadFile(dir.File("s.json")).find("\"sampler\": \"zsobol\""), std::string::npos);
  ASSERT_EQ(run("").status, 0);
  EXPECT_NE(testing::ReadFile(dir.File("s.json")).find("\"sampler\": \"independent\""), std::string::npos);
  const testing::CommandResult bad = run("--sampler halton");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("zsobol"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace lanes
