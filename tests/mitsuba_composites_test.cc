// Mitsuba 3's composite BSDFs end to end, from inline scenes: twosided with two sides,
// blendbsdf, mask, null, normalmap and bumpmap against closed forms, pass-through as
// Mitsuba 3's path integrator treats it, and the errors for what Mitsuba refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>

#include "core/error.h"
#include "io/image_io.h"
#include "render/assembly/scene_loader.h"
#include "render/integrators/integrator.h"
#include "render/renderer.h"
#include "mitsuba_test_util.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::ExpectErrorWith;
using testing::LoadMitsuba;
using testing::TempDir;
using testing::WriteFile;

constexpr double kPiD = 3.14159265358979323846;

RenderResult RenderMitsuba(const TempDir& dir, const std::string& body) {
  Scene s = LoadMitsuba(dir, body);
  s.BuildAccel();
  return Render(s, RenderOptions{});
}

/// The centre pixel of a quad (`bsdf`) straight in front of the camera, lit by a point light of
/// intensity 3 at the camera, distance 4 (direct integrator): ρ/π · 3/16 for a diffuse ρ.
float CentrePixel(const std::string& bsdf, bool flip = false, const TempDir* in = nullptr) {
  // A test's TempDirs share one path, so a second one would wipe the caller's files.
  std::optional<TempDir> own;
  if (!in) own.emplace();
  const TempDir& dir = in ? *in : *own;
  const RenderResult r = RenderMitsuba(dir, R"(<integrator type="direct"/>
<sensor type="perspective"><float name="fov" value="2"/>
  <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
  <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
  <film type="hdrfilm"><integer name="width" value="9"/><integer name="height" value="9"/><rfilter type="box"/></film></sensor>
<shape type="rectangle"><boolean name="flip_normals" value=")" + std::string(flip ? "true" : "false") + "\"/>" + bsdf + R"(</shape>
<emitter type="point"><float name="intensity" value="3"/><point name="position" value="0, 0, 4"/></emitter>)");
  return r.rgb[(4 * 9 + 4) * 3];
}

std::string Diffuse(float r) {
  return "<bsdf type=\"diffuse\"><float name=\"reflectance\" value=\"" + std::to_string(r) + "\"/></bsdf>";
}
float DiffuseCentre(double r, double cos_factor = 1.0) { return float(r / kPiD * 3.0 / 16.0 * cos_factor); }

TEST(MitsubaComposites, TwoSidedWithTwoBsdfsShowsEachOnItsSide) {
  const std::string two = "<bsdf type=\"twosided\">" + Diffuse(0.6f) + Diffuse(0.3f) + "</bsdf>";
  EXPECT_NEAR(CentrePixel(two, false), DiffuseCentre(0.6), 1e-3 * DiffuseCentre(0.6));
  EXPECT_NEAR(CentrePixel(two, true), DiffuseCentre(0.3), 1e-3 * DiffuseCentre(0.3));
}

TEST(MitsubaComposites, BlendIsTheWeightedSum) {
  const std::string blend = "<bsdf type=\"blendbsdf\"><float name=\"weight\" value=\"0.25\"/>" + Diffuse(0.2f) +
                            Diffuse(0.6f) + "</bsdf>";
  const float want = DiffuseCentre(0.75 * 0.2 + 0.25 * 0.6);
  EXPECT_NEAR(CentrePixel(blend), want, 1e-3 * want);
}

TEST(MitsubaComposites, FlatNormalMapIsNoMapAndATiltedOneTheAnalyticAnswer) {
  const float plain = CentrePixel(Diffuse(0.6f));
  const std::string flat = R"(<bsdf type="normalmap"><rgb name="normalmap" value="0.5, 0.5, 1"/>)" + Diffuse(0.6f) +
                           "</bsdf>";
  EXPECT_NEAR(CentrePixel(flat), plain, 1e-6 * plain);
  // A constant map tilting the normal by 30 degrees: Mitsuba's diffuse in the tilted frame
  // sees the light (along the unperturbed normal) at cos 30.
  const double t = 30 * kPiD / 180;
  const std::string tilted = "<bsdf type=\"normalmap\"><rgb name=\"normalmap\" value=\"" +
                             std::to_string(0.5 + 0.5 * std::sin(t)) + ", 0.5, " +
                             std::to_string(0.5 + 0.5 * std::cos(t)) + "\"/>" + Diffuse(0.6f) + "</bsdf>";
  const float want = DiffuseCentre(0.6, std::cos(t));
  EXPECT_NEAR(CentrePixel(tilted), want, 1e-3 * want);
}

TEST(MitsubaComposites, ConstantBumpMapChangesNothing) {
  TempDir dir;
  WriteExr(dir.File("h.exr"), RgbImage{2, 2, std::vector<float>(12, 0.4f)});
  const std::string bump = "<bsdf type=\"bumpmap\"><float name=\"scale\" value=\"3\"/>"
                           "<texture type=\"bitmap\" name=\"arbitrary\"><string name=\"filename\" value=\"" +
                           dir.File("h.exr") + "\"/></texture>" + Diffuse(0.6f) + "</bsdf>";
  const float plain = CentrePixel(Diffuse(0.6f), false, &dir);
  EXPECT_NEAR(CentrePixel(bump, false, &dir), plain, 1e-5 * plain);
}

/// A camera looking at a large quad (`bsdf`) with a constant emitter (radiance 0.7) behind
/// and around it, path integrator with `integrator` parameters, 64 samples a pixel. Returns the
/// mean over the image.
double ThroughQuad(const std::string& bsdf, const std::string& integrator = "") {
  TempDir dir;
  const RenderResult r = RenderMitsuba(dir, "<integrator type=\"path\">" + integrator + R"(</integrator>
<sensor type="perspective"><float name="fov" value="20"/>
  <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
  <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="8"/><rfilter type="box"/></film></sensor>
<shape type="rectangle"><transform name="to_world"><scale value="10"/></transform>)" + bsdf + R"(</shape>
<emitter type="constant"><rgb name="radiance" value="0.7"/></emitter>)");
  double sum = 0;
  for (size_t i = 0; i < r.rgb.size(); i += 3) sum += r.rgb[i];
  return sum / double(r.rgb.size() / 3);
}

TEST(MitsubaComposites, MaskOfOpacityZeroAndNullAreInvisible) {
  // Every camera ray passes straight through (a delta of weight 1) and finds the emitter with
  // full weight; emitter sampling at the quad adds opacity · f = 0. No noise at all.
  EXPECT_NEAR(ThroughQuad("<bsdf type=\"mask\"><float name=\"opacity\" value=\"0\"/>" + Diffuse(0.5f) + "</bsdf>"),
              0.7, 1e-6);
  EXPECT_NEAR(ThroughQuad("<bsdf type=\"null\"/>"), 0.7, 1e-6);
}

TEST(MitsubaComposites, HalfOpaqueBlackMaskPassesHalfTheLight) {
  // Each sample passes (radiance 0.7) with probability 1 − opacity, else meets black: the
  // mean over 16·8·64 samples is 0.35 with standard deviation 0.35/sqrt(8192).
  const double mean = ThroughQuad("<bsdf type=\"mask\"><float name=\"opacity\" value=\"0.5\"/>" + Diffuse(0.0f) + "</bsdf>");
  EXPECT_NEAR(mean, 0.35, 5 * 0.35 / std::sqrt(8192.0));
}

TEST(MitsubaComposites, NullCrossingsCountTowardsMaxDepth) {
  // Mitsuba 3's path integrator counts a null crossing as a bounce (depth += 1 whatever was
  // sampled): with max_depth 1 only what the camera ray hits first is seen, here nothing.
  EXPECT_EQ(ThroughQuad("<bsdf type=\"null\"/>", "<integer name=\"max_depth\" value=\"1\"/>"), 0.0);
  EXPECT_NEAR(ThroughQuad("<bsdf type=\"null\"/>", "<integer name=\"max_depth\" value=\"2\"/>"), 0.7, 1e-6);
}

TEST(MitsubaComposites, WhatMitsubaRefusesIsAnError) {
  TempDir dir;
  const auto shape = [](const std::string& bsdf) {
    return "<shape type=\"rectangle\">" + bsdf + "</shape>";
  };
  ExpectErrorWith([&] { LoadMitsuba(dir, shape("<bsdf type=\"blendbsdf\"><float name=\"weight\" value=\"0.5\"/>" +
                                               Diffuse(0.5f) + "</bsdf>")); },
                  dir.File("m.xml"), "needs 2 nested <bsdf>, got 1");
  ExpectErrorWith([&] { LoadMitsuba(dir, shape("<bsdf type=\"blendbsdf\">" + Diffuse(0.5f) + Diffuse(0.2f) + "</bsdf>")); },
                  dir.File("m.xml"), "needs a 'weight'");
  ExpectErrorWith([&] { LoadMitsuba(dir, shape("<bsdf type=\"twosided\"><bsdf type=\"dielectric\"/></bsdf>")); },
                  dir.File("m.xml"), "without transmission");
  ExpectErrorWith([&] { LoadMitsuba(dir, shape("<bsdf type=\"twosided\"><bsdf type=\"mask\">" + Diffuse(0.5f) +
                                               "</bsdf></bsdf>")); },
                  dir.File("m.xml"), "without transmission");
  ExpectErrorWith([&] { LoadMitsuba(dir, shape("<bsdf type=\"normalmap\">" + Diffuse(0.5f) + "</bsdf>")); },
                  dir.File("m.xml"), "needs a <texture name=\"normalmap\">");
  ExpectErrorWith([&] { LoadMitsuba(dir, shape("<bsdf type=\"bumpmap\">" + Diffuse(0.5f) + "</bsdf>")); },
                  dir.File("m.xml"), "needs a nested <texture>");
  ExpectErrorWith([&] { LoadMitsuba(dir, shape("<bsdf type=\"null\"><float name=\"opacity\" value=\"1\"/></bsdf>")); },
                  dir.File("m.xml"), "opacity");
  ExpectErrorWith([&] { LoadMitsuba(dir, shape("<bsdf type=\"mask\"/>")); }, dir.File("m.xml"),
                  "needs 1 nested <bsdf>, got 0");
  ExpectErrorWith([&] { LoadMitsuba(dir, shape("<bsdf type=\"mask\"><texture type=\"bitmap\" name=\"opacty\"/>" +
                                               Diffuse(0.5f) + "</bsdf>")); },
                  dir.File("m.xml"), "<texture name=\"opacty\"> is not a texturable parameter");
}

}  // namespace
}  // namespace lanes
