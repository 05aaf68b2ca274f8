// Mitsuba 3's emitters end to end, from inline Mitsuba XML: a diffuse plane under a spot (on
// its axis and on its falloff ramp) and under a directional light against the closed form
// ρ/π · E, a textured area emitter seen directly, an envmap scene, and bad input naming
// file:line.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "io/image_io.h"
#include "render/assembly/scene_loader.h"
#include "render/renderer.h"
#include "mitsuba_test_util.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::ExpectErrorWith;
using testing::LoadMitsuba;
using testing::TempDir;
using testing::WriteFile;

/// A narrow (2°) view down −z from `eye` onto the point below it, 9 × 9 pixels.
std::string Camera(const std::string& eye, const std::string& target, int spp = 4) {
  return R"(<sensor type="perspective"><float name="fov" value="2"/>
  <transform name="to_world"><lookat origin=")" + eye + "\" target=\"" + target + R"(" up="0, 1, 0"/></transform>
  <sampler type="independent"><integer name="sample_count" value=")" + std::to_string(spp) + R"("/></sampler>
  <film type="hdrfilm"><integer name="width" value="9"/><integer name="height" value="9"/><rfilter type="box"/></film></sensor>)";
}

constexpr const char* kPlane = R"(<shape type="rectangle"><transform name="to_world"><scale value="4"/></transform>
  <bsdf type="diffuse"><float name="reflectance" value="0.6"/></bsdf></shape>)";

/// The mean of the centre 3 × 3 pixels' green channel.
float CentreMean(Scene& s) {
  s.BuildAccel();
  RenderOptions options;
  options.seed = 3;
  const RenderResult r = Render(s, options);
  float sum = 0;
  for (int y = 3; y < 6; ++y)
    for (int x = 3; x < 6; ++x) sum += r.rgb[(y * 9 + x) * 3 + 1];
  return sum / 9;
}

TEST(MitsubaEmitterScene, DiffusePlaneUnderASpotOnItsAxis) {
  TempDir dir;
  Scene s = LoadMitsuba(dir, Camera("0, 0, 4", "0, 0, 0") + kPlane + R"(<integrator type="path"/>
<emitter type="spot"><rgb name="intensity" value="2, 5, 1"/>
  <transform name="to_world"><lookat origin="0, 0, 3" target="0, 0, 0" up="0, 1, 0"/></transform></emitter>)");
  // E = I / d² on the axis (cos θ = 1 at the plane), L = ρ/π · E; across the centre pixels
  // the distance and cosine change by under 1e-4.
  const float expected = 0.6f / float(M_PI) * 5.0f / 9.0f;
  EXPECT_NEAR(CentreMean(s), expected, 1e-3f * expected);
}

TEST(MitsubaEmitterScene, DiffusePlaneOnASpotsFalloffRamp) {
  // Aimed 25° away from the point seen, with cutoff 30° and beam 20°: half the intensity.
  TempDir dir;
  const double aim = 3 * std::tan(25 * M_PI / 180);
  Scene s = LoadMitsuba(dir, Camera("0, 0, 4", "0, 0, 0") + kPlane + R"(<integrator type="path"/>
<emitter type="spot"><float name="intensity" value="4"/><float name="cutoff_angle" value="30"/>
  <float name="beam_width" value="20"/>
  <transform name="to_world"><lookat origin="0, 0, 3" target=")" + std::to_string(aim) + R"(, 0, 0" up="0, 1, 0"/></transform></emitter>)");
  const float expected = 0.6f / float(M_PI) * 4.0f * 0.5f / 9.0f;
  // The falloff is linear across the centre pixels (±0.15°), so their mean is its centre value.
  EXPECT_NEAR(CentreMean(s), expected, 5e-3f * expected);
}

TEST(MitsubaEmitterScene, DiffusePlaneUnderADirectionalLight) {
  for (const char* orientation :
       {R"(<vector name="direction" value="-0.8660254, 0, -0.5"/>)",
        R"(<transform name="to_world"><lookat origin="0, 0, 0" target="-0.8660254, 0, -0.5" up="0, 1, 0"/></transform>)"}) {
    TempDir dir;
    Scene s = LoadMitsuba(dir, Camera("0, 0, 4", "0, 0, 0") + kPlane + "<integrator type=\"path\"/>\n" +
                                   "<emitter type=\"directional\"><float name=\"irradiance\" value=\"2\"/>" + orientation +
                                   "</emitter>");
    // Arriving 60° from the normal: E cos θ = 1, the same at every point of the plane.
    const float expected = 0.6f / float(M_PI) * 2.0f * 0.5f;
    EXPECT_NEAR(CentreMean(s), expected, 1e-4f * expected) << orientation;
  }
}

TEST(MitsubaEmitterScene, TexturedAreaEmitterShowsItsTexture) {
  // A 2 × 1 texture on a rectangle (uv = ((x + 1)/2, (y + 1)/2)): the point at u = ¼ shows
  // texel 0 exactly, the point at u = ¾ texel 1.
  TempDir dir;
  WriteExr(dir.File("tex.exr"), RgbImage{2, 1, {1, 2, 3, 5, 6, 7}});
  const std::string emitter = R"(<shape type="rectangle"><bsdf type="diffuse"><float name="reflectance" value="0"/></bsdf>
  <emitter type="area"><texture type="bitmap" name="radiance"><string name="filename" value="tex.exr"/></texture></emitter></shape>
<integrator type="path"/>)";
  Scene left = LoadMitsuba(dir, Camera("-0.5, 0, 4", "-0.5, 0, 0") + emitter);
  EXPECT_NEAR(CentreMean(left), 2.0f, 0.05f);
  Scene right = LoadMitsuba(dir, Camera("0.5, 0, 4", "0.5, 0, 0") + emitter);
  EXPECT_NEAR(CentreMean(right), 6.0f, 0.15f);
}

TEST(MitsubaEmitterScene, EnvmapLightsADiffusePlane) {
  // A constant map of 1.5 scaled by 2: an upward-facing plane sees half the sky, L = ρ · 3.
  TempDir dir;
  WriteExr(dir.File("env.exr"), RgbImage{4, 3, std::vector<float>(4 * 3 * 3, 1.5f)});
  Scene s = LoadMitsuba(dir, Camera("0, 0, 4", "0, 0, 0", 256) + kPlane + R"(<integrator type="path"/>
<emitter type="envmap"><string name="filename" value="env.exr"/><float name="scale" value="2"/>
  <boolean name="mis_compensation" value="false"/></emitter>)");
  EXPECT_NEAR(CentreMean(s), 0.6f * 3.0f, 0.03f);
}

TEST(MitsubaEmitterScene, EnvmapReadsSrgbPngsAsLinear) {
  TempDir dir;
  WritePng(dir.File("env.png"), RgbImage{4, 3, std::vector<float>(4 * 3 * 3, 0.5f)});
  const float linear = ReadPng(dir.File("env.png")).rgb[0];
  Scene s = LoadMitsuba(dir, Camera("0, 0, 4", "0, 0, 0") + R"(<emitter type="envmap"><string name="filename" value="env.png"/>
  <float name="scale" value="3"/></emitter>)");
  s.BuildAccel();  // which builds the light set
  EXPECT_NEAR(linear, 0.5f, 0.01f);
  EXPECT_NEAR(s.lights.Background(Vec3(0.6f, 0.0f, 0.8f)).x, 3 * linear, 1e-5f);
}

TEST(MitsubaEmitterScene, BadEmittersAreErrorsAtTheirLine) {
  TempDir dir;
  const std::string sensor = Camera("0, 0, 4", "0, 0, 0") + "\n";  // the emitter is on line 6
  const std::string at = dir.File("m.xml") + ":6:";
  const auto load = [&](const std::string& emitter) { LoadMitsuba(dir, sensor + emitter); };
  WriteExr(dir.File("t.exr"), RgbImage{2, 2, std::vector<float>(12, 1.0f)});
  ExpectErrorWith([&] { load(R"(<emitter type="spot"><float name="cutoff_angle" value="0"/></emitter>)"); }, at,
                  "'cutoff_angle' must be in (0, 180]");
  ExpectErrorWith([&] { load(R"(<emitter type="spot"><float name="cutoff_angle" value="190"/></emitter>)"); }, at,
                  "'cutoff_angle' must be in (0, 180]");
  ExpectErrorWith([&] { load(R"(<emitter type="spot"><float name="beam_width" value="25"/></emitter>)"); }, at,
                  "'beam_width' must be in [0, cutoff_angle = 20]");
  ExpectErrorWith([&] { load(R"(<emitter type="spot"><rgb name="intensity" value="1, -1, 1"/></emitter>)"); }, at,
                  "'intensity' must be finite and non-negative");
  ExpectErrorWith([&] { load(R"(<emitter type="spot"><float name="cutoff_angle" value="100"/>
<texture type="bitmap" name="texture"><string name="filename" value="t.exr"/></texture></emitter>)"); },
                  at, "'cutoff_angle' must be in (0, 90) degrees with a texture");
  ExpectErrorWith([&] { load(R"(<emitter type="spot"><texture type="bitmap" name="intensity"/></emitter>)"); }, at,
                  "'intensity' cannot be spatially varying");
  ExpectErrorWith([&] { load(R"(<emitter type="spot"><float name="cutof_angle" value="10"/></emitter>)"); }, at,
                  "'cutof_angle' is not a parameter");
  ExpectErrorWith([&] { load(R"(<emitter type="directional"><vector name="direction" value="0, 0, 0"/></emitter>)"); },
                  at, "'direction' must give a finite, non-zero direction");
  ExpectErrorWith([&] { load(R"(<emitter type="directional"><vector name="direction" value="0, 0, 1"/>
<transform name="to_world"><rotate x="1" angle="10"/></transform></emitter>)"); },
                  dir.File("m.xml") + ":7:", "takes direction or to_world, not both");
  ExpectErrorWith([&] { load(R"(<emitter type="directional"><float name="irradiance" value="-2"/></emitter>)"); }, at,
                  "'irradiance' must be finite and non-negative");
  WriteExr(dir.File("tiny.exr"), RgbImage{2, 2, std::vector<float>(12, 1.0f)});
  ExpectErrorWith([&] { load(R"(<emitter type="envmap"><string name="filename" value="tiny.exr"/></emitter>)"); }, at,
                  "at least 2 x 3 pixels");
}

}  // namespace
}  // namespace lanes
