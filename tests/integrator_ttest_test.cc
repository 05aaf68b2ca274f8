// The integrators of this version against analytic answers, through the same t-test Nori
// uses (<test type="ttest">), plus negative controls that show the test can fail.
#include <gtest/gtest.h>

#include <cmath>

#include "core/vec.h"
#include "harness/ttest_runner.h"
#include "scene/scene_node.h"
#include "scene/xml_reader.h"
#include "analytic_scenes.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::TempDir;
using testing::WriteFile;
using namespace lanes::testing;

constexpr uint64_t kSamples = 100000;
constexpr double kAlpha = 0.01;

TTestOutcome RunScene(const TempDir& dir, const std::string& body, double reference) {
  const std::string path = dir.File("scene.xml");
  auto root = ParseSceneText("<scene>" + body + "</scene>", path);
  return RunSceneTTest(*root, path, kSamples, reference, 1);
}

TEST(IntegratorTTest, SimplePointLightOverPlane) {
  // Light of power 4π² at (0.3, 0, 1) over the plane z = 0 facing up: L = cos θ / d² = 1/d³.
  TempDir dir;
  WriteFile(dir.File("ground.obj"), Square(50, 0, true));
  const double h = 2, fov = 60;
  const double reference = ImageMean(h, fov, [](double x, double y) {
    const double d2 = (x - 0.3) * (x - 0.3) + y * y + 1;
    return 1.0 / (d2 * std::sqrt(d2));
  });
  const double phi = 4 * kPiD * kPiD;
  char integrator[256];
  std::snprintf(integrator, sizeof integrator,
                R"(<integrator type="simple"><point name="position" value="0.3,0,1"/><color name="energy" value="%.9g,%.9g,%.9g"/></integrator>)",
                phi, phi, phi);
  const std::string body = std::string(integrator) + DownCamera(h, fov) + R"(<mesh type="obj"><string name="filename" value="ground.obj"/></mesh>)";
  const TTestOutcome ok = RunScene(dir, body, reference);
  EXPECT_GT(ok.p_value, kAlpha) << "mean " << ok.mean << " reference " << reference;
  const TTestOutcome off = RunScene(dir, body, reference * 1.02);
  EXPECT_LT(off.p_value, kAlpha) << "a 2% wrong reference must fail; mean " << off.mean;
}

TEST(IntegratorTTest, AverageVisibilityBetweenParallelPlanes) {
  // Ground at z = 0 facing up, ceiling at z = 1 facing down, av length 2: a uniform direction
  // is blocked iff cos θ ≥ h/length, so av = h/length = 0.5 everywhere (planes ≫ length).
  TempDir dir;
  WriteFile(dir.File("ground.obj"), Square(200, 0, true));
  WriteFile(dir.File("ceiling.obj"), Square(200, 1, false));
  const std::string body = R"(<integrator type="av"><float name="length" value="2"/></integrator>)" + DownCamera(0.5, 40) +
                           R"(<mesh type="obj"><string name="filename" value="ground.obj"/></mesh>
                              <mesh type="obj"><string name="filename" value="ceiling.obj"/></mesh>)";
  const TTestOutcome ok = RunScene(dir, body, 0.5);
  EXPECT_GT(ok.p_value, kAlpha) << "mean " << ok.mean;
  EXPECT_NEAR(ok.variance, 0.25, 0.01);  // Bernoulli(1/2)
  EXPECT_LT(RunScene(dir, body, 0.51).p_value, kAlpha);
}

TEST(IntegratorTTest, AmbientOcclusionUnderASquareMatchesLambertsFormula) {
  TempDir dir;
  const double a = 0.5, h = 0.6;
  WriteFile(dir.File("ground.obj"), Square(100, 0, true));
  WriteFile(dir.File("roof.obj"), Square(a, h, false));
  // The camera looks down from z = 0.3, under the roof.
  const double cam = 0.3, fov = 90;
  const double reference = ImageMean(cam, fov, [&](double x, double y) { return UnoccludedAo(x, y, a, h); });
  const std::string body = R"(<integrator type="ao"/>)" + DownCamera(cam, fov) +
                           R"(<mesh type="obj"><string name="filename" value="ground.obj"/></mesh>
                              <mesh type="obj"><string name="filename" value="roof.obj"/></mesh>)";
  const TTestOutcome ok = RunScene(dir, body, reference);
  EXPECT_GT(ok.p_value, kAlpha) << "mean " << ok.mean << " reference " << reference;
  EXPECT_LT(RunScene(dir, body, reference + 0.01).p_value, kAlpha);
}

/// Solid angle of triangle (a, b, c) seen from the origin (Van Oosterom and Strackee 1983,
/// "The Solid Angle of a Plane Triangle").
double TriangleSolidAngle(const double a[3], const double b[3], const double c[3]) {
  auto dot = [](const double* u, const double* v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; };
  const double bc[3] = {b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]};
  const double la = std::sqrt(dot(a, a)), lb = std::sqrt(dot(b, b)), lc = std::sqrt(dot(c, c));
  const double denominator = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
  return 2.0 * std::fabs(std::atan2(std::fabs(dot(a, bc)), denominator));
}

TEST(IntegratorTTest, AverageVisibilityUnderADisk) {
  // A 64-sided disk of radius R at height h over the ground, av length longer than any
  // distance to it: av = 1 − Ω/2π, Ω the solid angle of the polygon from the ground point.
  TempDir dir;
  const int sides = 64;
  const double radius = 0.4, h = 0.5;
  std::string disk = "v 0 0 0.5\n";
  for (int i = 0; i < sides; ++i)
    disk += "v " + std::to_string(radius * std::cos(2 * kPiD * i / sides)) + " " +
            std::to_string(radius * std::sin(2 * kPiD * i / sides)) + " 0.5\n";
  for (int i = 0; i < sides; ++i) disk += "f 1 " + std::to_string(2 + (i + 1) % sides) + " " + std::to_string(2 + i) + "\n";
  WriteFile(dir.File("disk.obj"), disk);
  WriteFile(dir.File("ground.obj"), Square(100, 0, true));
  // The reference uses the same vertices as the file (to its printed precision).
  std::vector<double> vx(sides), vy(sides);
  for (int i = 0; i < sides; ++i) {
    vx[i] = std::stod(std::to_string(radius * std::cos(2 * kPiD * i / sides)));
    vy[i] = std::stod(std::to_string(radius * std::sin(2 * kPiD * i / sides)));
  }
  const double cam = 0.25, fov = 100;
  const double reference = ImageMean(cam, fov, [&](double x, double y) {
    double omega = 0;
    for (int i = 0; i < sides; ++i) {
      const int k = (i + 1) % sides;
      const double o[3] = {-x, -y, h}, p[3] = {vx[i] - x, vy[i] - y, h}, q[3] = {vx[k] - x, vy[k] - y, h};
      omega += TriangleSolidAngle(o, p, q);
    }
    return 1.0 - omega / (2 * kPiD);
  });
  const std::string body = R"(<integrator type="av"><float name="length" value="50"/></integrator>)" + DownCamera(cam, fov) +
                           R"(<mesh type="obj"><string name="filename" value="ground.obj"/></mesh>
                              <mesh type="obj"><string name="filename" value="disk.obj"/></mesh>)";
  const TTestOutcome ok = RunScene(dir, body, reference);
  EXPECT_GT(ok.p_value, kAlpha) << "mean " << ok.mean << " reference " << reference;
  EXPECT_LT(RunScene(dir, body, reference + 0.01).p_value, kAlpha);
}

TEST(IntegratorTTest, TestFileRootRunsThroughTheCommandLine) {
  TempDir dir;
  WriteFile(dir.File("ground.obj"), Square(200, 0, true));
  WriteFile(dir.File("ceiling.obj"), Square(200, 1, false));
  auto scene = [&](double length) {
    return R"(<scene><integrator type="av"><float name="length" value=")" + std::to_string(length) + R"("/></integrator>)" +
           DownCamera(0.5, 40) +
           R"(<mesh type="obj"><string name="filename" value="ground.obj"/></mesh><mesh type="obj"><string name="filename" value="ceiling.obj"/></mesh></scene>)";
  };
  WriteFile(dir.File("pass.xml"), R"(<test type="ttest"><string name="references" value="0.5, 0.25"/>)" + scene(2) + scene(4) + "</test>");
  auto pass = testing::RunLanesBinary("'" + dir.File("pass.xml") + "'");
  EXPECT_EQ(pass.status, 0) << pass.output;
  EXPECT_NE(pass.output.find("Passed 2/2"), std::string::npos) << pass.output;
  WriteFile(dir.File("fail.xml"), R"(<test type="ttest"><string name="references" value="0.5, 0.3"/>)" + scene(2) + scene(4) + "</test>");
  auto fail = testing::RunLanesBinary("render '" + dir.File("fail.xml") + "'");
  EXPECT_EQ(fail.status, 1) << fail.output;
  EXPECT_NE(fail.output.find("Passed 1/2"), std::string::npos) << fail.output;
  WriteFile(dir.File("count.xml"), R"(<test type="ttest"><string name="references" value="0.5"/>)" + scene(2) + scene(4) + "</test>");
  auto count = testing::RunLanesBinary("'" + dir.File("count.xml") + "'");
  EXPECT_EQ(count.status, 1);
  EXPECT_NE(count.output.find("'references' has 1 values for 2 scenes"), std::string::npos) << count.output;
  WriteFile(dir.File("nan.xml"), R"(<test type="ttest"><string name="references" value="0.5, nan"/>)" + scene(2) + scene(4) + "</test>");
  auto nan = testing::RunLanesBinary("'" + dir.File("nan.xml") + "'");
  EXPECT_EQ(nan.status, 1);
  EXPECT_NE(nan.output.find("nan.xml:1:"), std::string::npos) << nan.output;
  EXPECT_NE(nan.output.find("'references'"), std::string::npos) << nan.output;
}

}  // namespace
}  // namespace lanes
