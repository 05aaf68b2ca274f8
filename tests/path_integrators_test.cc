// Nori's direct and path integrators against analytic answers with Nori's t-test: a furnace
// (1/(1 − albedo)) for every path integrator, a square area light over a plane (Lambert's
// formula) for every direct and path integrator, plus agreement between estimators, spp
// invariance and thread-count determinism of whole renders.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>

#include "analytic_scenes.h"
#include "harness/statistics.h"
#include "render/renderer.h"
#include "render/assembly/scene_loader.h"
#include "harness/ttest_runner.h"
#include "scene/scene_node.h"
#include "scene/xml_reader.h"
#include "test_util.h"

namespace lanes {
namespace {

using namespace lanes::testing;

constexpr uint64_t kSamples = 40000;
constexpr double kAlpha = 0.01;

const char* const kPathIntegrators[] = {"path_simple", "path", "path_mats", "path_ems", "path_mis", "mipath"};
const char* const kDirectIntegrators[] = {"direct", "direct_ems", "direct_mats", "direct_mis", "whitted"};

TTestOutcome RunScene(const TempDir& dir, const std::string& body, double reference, uint64_t samples = kSamples) {
  const std::string path = dir.File("scene.xml");
  auto root = ParseSceneText("<scene>" + body + "</scene>", path);
  return RunSceneTTest(*root, path, samples, reference, 7);
}

/// A closed UV sphere of radius r about the origin whose triangles face inward, as OBJ text.
std::string InwardSphere(double r, int rings, int segments) {
  std::string obj;
  char line[128];
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double theta = kPiD * i / rings, phi = 2 * kPiD * j / segments;
      std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", r * std::sin(theta) * std::cos(phi),
                    r * std::sin(theta) * std::sin(phi), r * std::cos(theta));
      obj += line;
    }
  auto index = [&](int i, int j) { return i * segments + (j % segments) + 1; };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      // Outward winding would be (a, b, c); reversed so cross(p1 − p0, p2 − p0) points inward.
      const int a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
      if (i > 0) {
        std::snprintf(line, sizeof line, "f %d %d %d\n", a, d, c);
        obj += line;
      }
      if (i + 1 < rings) {
        std::snprintf(line, sizeof line, "f %d %d %d\n", a, c, b);
        obj += line;
      }
    }
  return obj;
}

std::string FurnaceBody(const std::string& integrator, double albedo) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, R"(
      <camera type="perspective"><transform name="toWorld"><lookat origin="0,0,0" target="0.3,0.2,1" up="0,1,0"/></transform>
        <float name="fov" value="70"/><integer name="width" value="16"/><integer name="height" value="16"/></camera>
      <mesh type="obj"><string name="filename" value="sphere.obj"/>
        <bsdf type="diffuse"><color name="albedo" value="%g,%g,%g"/></bsdf>
        <emitter type="area"><color name="radiance" value="1,1,1"/></emitter></mesh>)",
                albedo, albedo, albedo);
  return IntegratorElement(integrator) + buf;
}

TEST(PathIntegrators, FurnaceGivesOneOverOneMinusAlbedo) {
  // Inside a closed emitter of radiance 1 and albedo a: L = 1 + a·L, so L = 1/(1 − a).
  TempDir dir;
  WriteFile(dir.File("sphere.obj"), InwardSphere(1.0, 24, 48));
  const double albedo = 0.5, reference = 1.0 / (1.0 - albedo);
  for (const char* type : kPathIntegrators) {
    const TTestOutcome ok = RunScene(dir, FurnaceBody(type, albedo), reference);
    EXPECT_GT(ok.p_value, kAlpha) << type << ": mean " << ok.mean << " reference " << reference;
  }
  // Negative control: a 2% wrong reference fails.
  const TTestOutcome off = RunScene(dir, FurnaceBody("path_mis", albedo), reference * 1.02);
  EXPECT_LT(off.p_value, kAlpha) << "mean " << off.mean;
}

TEST(PathIntegrators, ConvexObjectUnderAConstantSkyReflectsAlbedoTimesSky) {
  // A convex diffuse object cannot see itself: under a distantdisk of 180° (radiance 1)
  // every point reflects exactly albedo × 1. The camera sees nothing but the sphere.
  TempDir dir;
  std::string sphere = InwardSphere(1.0, 24, 48), outward;
  for (size_t at = 0, end; at < sphere.size(); at = end + 1) {
    end = sphere.find('\n', at);
    std::string line = sphere.substr(at, end - at);
    int a, b, c;
    if (std::sscanf(line.c_str(), "f %d %d %d", &a, &b, &c) == 3) line = "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(b);
    outward += line + "\n";
  }
  WriteFile(dir.File("ball.obj"), outward);
  const double albedo = 0.6;
  for (const char* type : kPathIntegrators) {
    char body[1024];
    std::snprintf(body, sizeof body, R"(<integrator type="%s"/>
        <camera type="perspective"><transform name="toWorld"><lookat origin="0.2,-3,0.1" target="0,0,0" up="0,0,1"/></transform>
          <float name="fov" value="10"/><integer name="width" value="16"/><integer name="height" value="16"/></camera>
        <mesh type="obj"><string name="filename" value="ball.obj"/><bsdf type="diffuse"><color name="albedo" value="%g,%g,%g"/></bsdf></mesh>
        <emitter type="distantdisk"><color name="radiance" value="1,1,1"/><float name="thetaA" value="180"/></emitter>)",
                  type, albedo, albedo, albedo);
    const TTestOutcome ok = RunScene(dir, body, albedo);
    EXPECT_GT(ok.p_value, kAlpha) << type << ": mean " << ok.mean << " reference " << albedo;
  }
}

TEST(PathIntegrators, MaxDepthTruncatesTheFurnaceSeries) {
  // With at most d segments the furnace gives 1 + a + … + a^(d−1).
  TempDir dir;
  WriteFile(dir.File("sphere.obj"), InwardSphere(1.0, 24, 48));
  const double albedo = 0.5;
  for (int depth : {1, 2, 3}) {
    double reference = 0;
    for (int k = 0; k < depth; ++k) reference += std::pow(albedo, k);
    const std::string body = FurnaceBody("path_mis", albedo);
    const std::string limited = "<integrator type=\"path_mis\"><integer name=\"maxDepth\" value=\"" +
                                std::to_string(depth) + "\"/></integrator>" + body.substr(body.find("/>") + 2);
    const TTestOutcome ok = RunScene(dir, limited, reference);
    EXPECT_GT(ok.p_value, kAlpha) << "maxDepth " << depth << ": mean " << ok.mean << " reference " << reference;
  }
}

/// A square light of half-size a at height h facing down over a ground plane of albedo ρ,
/// seen by a camera under the light. The light's own BSDF is black, so nothing bounces back
/// and every integrator's answer is the direct light Lo = ρ·L·F, F from Lambert's formula.
TEST(PathIntegrators, SquareLightMatchesLambertsFormula) {
  TempDir dir;
  const AreaLightScene scene;
  scene.Write(dir);
  const double reference = scene.Reference();
  for (const char* list : {"direct", "path"}) {
    const auto& types = std::strcmp(list, "direct") == 0 ? std::vector<const char*>(std::begin(kDirectIntegrators), std::end(kDirectIntegrators))
                                                          : std::vector<const char*>(std::begin(kPathIntegrators), std::end(kPathIntegrators));
    for (const char* type : types) {
      const TTestOutcome ok = RunScene(dir, scene.Body(type), reference);
      EXPECT_GT(ok.p_value, kAlpha) << type << ": mean " << ok.mean << " reference " << reference;
    }
  }
  const TTestOutcome off = RunScene(dir, scene.Body("direct_mis"), reference * 1.02);
  EXPECT_LT(off.p_value, kAlpha) << "a 2% wrong reference must fail; mean " << off.mean;
}

/// Welch's two-sided p-value that two sample means of n samples each are equal.
double WelchPValue(const TTestOutcome& a, const TTestOutcome& b, uint64_t n) {
  const double se = std::sqrt(a.variance / double(n) + b.variance / double(n));
  return StudentTTwoSidedPValue(std::fabs(a.mean - b.mean) / std::max(se, 1e-12), double(2 * n - 2));
}

TEST(PathIntegrators, EmitterSamplingBsdfSamplingAndMisAgree) {
  // A glossy, indirectly lit scene with no closed form: the three estimators must agree.
  TempDir dir;
  WriteFile(dir.File("ground.obj"), Square(3, 0, true));
  WriteFile(dir.File("wall.obj"), "v -3 2 0\nv 3 2 0\nv 3 2 3\nv -3 2 3\nf 1 2 3 4\n");  // faces −y, the camera
  WriteFile(dir.File("light.obj"), Square(0.8, 1.5, false));
  const std::string scene = R"(
      <camera type="perspective"><transform name="toWorld"><lookat origin="0,-2,1.2" target="0,0.5,0.3" up="0,0,1"/></transform>
        <float name="fov" value="60"/><integer name="width" value="16"/><integer name="height" value="16"/></camera>
      <mesh type="obj"><string name="filename" value="ground.obj"/>
        <bsdf type="microfacet"><float name="alpha" value="0.3"/><color name="kd" value="0.5,0.5,0.5"/></bsdf></mesh>
      <mesh type="obj"><string name="filename" value="wall.obj"/><bsdf type="diffuse"><color name="albedo" value="0.85,0.8,0.75"/></bsdf></mesh>
      <mesh type="obj"><string name="filename" value="light.obj"/><emitter type="area"><color name="radiance" value="5,5,5"/></emitter></mesh>)";
  const uint64_t n = 60000;
  const TTestOutcome mis = RunScene(dir, IntegratorElement("path_mis") + scene, 0, n);
  const TTestOutcome ems = RunScene(dir, IntegratorElement("path_ems") + scene, 0, n);
  const TTestOutcome mats = RunScene(dir, IntegratorElement("path_mats") + scene, 0, n);
  EXPECT_GT(mis.mean, 0.01);
  EXPECT_GT(WelchPValue(mis, ems, n), kAlpha) << mis.mean << " vs " << ems.mean;
  EXPECT_GT(WelchPValue(mis, mats, n), kAlpha) << mis.mean << " vs " << mats.mean;
  EXPECT_LT(mis.variance, mats.variance) << "MIS should beat BSDF sampling on a small light";
  const TTestOutcome direct = RunScene(dir, IntegratorElement("direct_mis") + scene, 0, n);
  EXPECT_LT(WelchPValue(mis, direct, n), kAlpha) << "the test must see that direct lighting misses the bounces: " << mis.mean << " vs " << direct.mean << " var " << mis.variance;
}

/// Renders a scene file at the given spp and thread count.
RenderResult RenderFile(const std::string& path, int spp, int threads) {
  Scene scene = LoadScene(path);
  tbb::task_arena arena(threads);
  RenderResult result;
  arena.execute([&] {
    scene.BuildAccel();
    RenderOptions options;
    options.spp = spp;
    options.seed = 3;
    result = Render(scene, options);
  });
  return result;
}

TEST(PathIntegrators, ImagesDoNotDependOnTheThreadCount) {
  TempDir dir;
  const AreaLightScene s;
  s.Write(dir);
  for (const char* type : {"path_mis", "photonmapper"}) {
    std::string body = s.Body(type);
    if (std::strcmp(type, "photonmapper") == 0)
      body = R"(<integrator type="photonmapper"><integer name="photonCount" value="20000"/></integrator>)" +
             body.substr(body.find("/>") + 2);
    WriteFile(dir.File("scene.xml"), "<scene>" + body + "</scene>");
    const RenderResult one = RenderFile(dir.File("scene.xml"), 4, 1);
    const RenderResult two = RenderFile(dir.File("scene.xml"), 4, 2);
    ASSERT_EQ(one.rgb.size(), two.rgb.size());
    EXPECT_EQ(std::memcmp(one.rgb.data(), two.rgb.data(), one.rgb.size() * sizeof(float)), 0) << type;
  }
}

TEST(PathIntegrators, SampleCountDoesNotChangeTheExpectedImage) {
  // Whole renders at 1, 4 and 16 spp with the box filter, so each pixel is the mean of its
  // own samples: the residuals against each pixel's analytic value (by quadrature over the
  // pixel) must average to zero, t-tested with their own variance.
  TempDir dir;
  const AreaLightScene s;
  s.Write(dir);
  const int side = 32;
  WriteFile(dir.File("scene.xml"), "<scene>" + s.BoxFilteredBody("path_mis", side) + "</scene>");
  const std::vector<double> expected = s.PixelMeans(side);
  const double level = SidakLevel(kAlpha, 3);
  for (int spp : {1, 4, 16}) {
    const RenderResult image = RenderFile(dir.File("scene.xml"), spp, 2);
    ASSERT_EQ(image.rgb.size(), size_t(3 * side * side));
    const RunningStats residual = LuminanceResiduals(image.rgb, expected);
    const double t = std::fabs(residual.mean) / std::sqrt(residual.Variance() / double(residual.count));
    EXPECT_GT(StudentTTwoSidedPValue(t, double(residual.count - 1)), level)
        << spp << " spp: mean residual " << residual.mean;
  }
}

TEST(PathIntegrators, PhotonMapperConvergesToTheDirectLight) {
  // Density estimation is biased by the radius and noisy in the photon map (fixed per run),
  // so this is a tolerance check, not a t-test: small radius, many photons, 3% of the answer.
  TempDir dir;
  const AreaLightScene s;
  s.Write(dir);
  std::string body = s.Body("photonmapper");
  body = R"(<integrator type="photonmapper"><integer name="photonCount" value="400000"/><float name="photonRadius" value="0.03"/></integrator>)" +
         body.substr(body.find("/>") + 2);
  const double reference = s.Reference();
  const TTestOutcome pm = RunScene(dir, body, reference, 20000);
  EXPECT_NEAR(pm.mean, reference, 0.03 * reference);
}

TEST(PathIntegrators, BadParametersNameTheLine) {
  TempDir dir;
  const AreaLightScene s;
  s.Write(dir);
  for (const std::string& integrator :
       {std::string(R"(<integrator type="path_mis"><integer name="maxDepth" value="0"/></integrator>)"),
        std::string(R"(<integrator type="photonmapper"><integer name="photonCount" value="-5"/></integrator>)"),
        std::string(R"(<integrator type="photonmapper"><float name="photonRadius" value="-1"/></integrator>)")}) {
    std::string body = s.Body("path");
    body = integrator + body.substr(body.find("/>") + 2);
    try {
      auto root = ParseSceneText("<scene>" + body + "</scene>", dir.File("scene.xml"));
      AssembleScene(*root, dir.File("scene.xml"));
      ADD_FAILURE() << "accepted " << integrator;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("scene.xml:1:"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace lanes
