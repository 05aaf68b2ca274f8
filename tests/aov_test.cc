// --aov albedo,normal,depth: extra EXR channels that a denoiser can use, checked on a plane
// whose albedo, normal and distances are known.
#include <gtest/gtest.h>

#include <cmath>

#include "analytic_scenes.h"
#include "core/error.h"
#include "io/image_io.h"
#include "test_util.h"

namespace lanes {
namespace {

using namespace lanes::testing;

constexpr double kHeight = 2.0, kFov = 40.0;

std::string PlaneScene() {
  return "<scene><integrator type=\"path_mis\"/>" + DownCamera(kHeight, kFov) +
         R"(<mesh type="obj"><string name="filename" value="ground.obj"/>
              <bsdf type="diffuse"><color name="albedo" value="0.2,0.4,0.6"/></bsdf></mesh>
            <emitter type="point"><point name="position" value="0,0,3"/><color name="power" value="10,10,10"/></emitter></scene>)";
}

TEST(Aov, AlbedoNormalAndDepthOfAPlane) {
  TempDir dir;
  WriteFile(dir.File("ground.obj"), Square(100, 0, true));
  WriteFile(dir.File("scene.xml"), PlaneScene());
  const CommandResult run = RunLanesBinary("render '" + dir.File("scene.xml") + "' --spp 4 --quiet --aov albedo,normal,depth");
  ASSERT_EQ(run.status, 0) << run.output;
  int w = 0, h = 0;
  const std::string exr = dir.File("scene.exr");
  const std::vector<float> r = ReadExrChannel(exr, "albedo.R", &w, &h), b = ReadExrChannel(exr, "albedo.B", &w, &h);
  const std::vector<float> nz = ReadExrChannel(exr, "normal.Z", &w, &h), nx = ReadExrChannel(exr, "normal.X", &w, &h);
  const std::vector<float> depth = ReadExrChannel(exr, "depth.Z", &w, &h);
  ASSERT_EQ(w, 16);
  ASSERT_EQ(h, 16);
  const double c = 1.0 / std::tan(0.5 * kFov * kPiD / 180.0);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const size_t p = size_t(j) * w + i;
      EXPECT_NEAR(r[p], 0.2f, 1e-5);
      EXPECT_NEAR(b[p], 0.6f, 1e-5);
      EXPECT_NEAR(nz[p], 1.0f, 1e-5);
      EXPECT_NEAR(nx[p], 0.0f, 1e-5);
      // The pixel centre's ray meets the plane after h·|d|/dz; the filter averages a smooth function.
      const double x = (1 - 2 * (i + 0.5) / w) / c, y = (1 - 2 * (j + 0.5) / h) / c;
      const double expected = kHeight * std::sqrt(x * x + y * y + 1);
      EXPECT_NEAR(depth[p], expected, 0.01 * expected) << i << "," << j;
    }
}

TEST(Aov, OnlyWhenAskedAndNamesChecked) {
  TempDir dir;
  WriteFile(dir.File("ground.obj"), Square(100, 0, true));
  WriteFile(dir.File("scene.xml"), PlaneScene());
  ASSERT_EQ(RunLanesBinary("render '" + dir.File("scene.xml") + "' --spp 1 --quiet").status, 0);
  int w = 0, h = 0;
  EXPECT_THROW(ReadExrChannel(dir.File("scene.exr"), "albedo.R", &w, &h), Error);
  const CommandResult bad = RunLanesBinary("render '" + dir.File("scene.xml") + "' --aov albedo,shadows");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("unknown AOV 'shadows'"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace lanes
