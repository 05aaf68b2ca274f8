// The Mitsuba 3 assembler: Mitsuba's defaults and names, the same image as the same scene in
// Nori's format, a closed form, and errors for what lanes does not read.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>

#include "core/error.h"
#include "io/image_io.h"
#include "render/assembly/scene_loader.h"
#include "render/integrators/integrator.h"
#include "render/renderer.h"
#include "small_cornell.h"
#include "mitsuba_test_util.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::ErrorMessage;
using testing::ExpectErrorWith;
using testing::TempDir;
using testing::WriteFile;

/// A Mitsuba scene beside the quad mesh its shapes load.
Scene LoadMitsubaWithQuad(const TempDir& dir, const std::string& body, const SceneDefines& defines = {}) {
  WriteFile(dir.File("quad.obj"), testing::kQuadObj);
  return testing::LoadMitsuba(dir, body, defines);
}

constexpr const char* kSensor = R"(<sensor type="perspective"><float name="fov" value="40"/>
  <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="8"/></film></sensor>)";

TEST(MitsubaScene, MitsubaDefaults) {
  TempDir dir;
  Scene s = LoadMitsubaWithQuad(dir, R"(<sensor type="perspective"/>)");
  EXPECT_EQ(s.camera.width(), 768);
  EXPECT_EQ(s.camera.height(), 576);
  // A 50 mm lens: Mitsuba measures its field of view along the diagonal of 36 x 24 mm film,
  // here on a 768 x 576 image.
  const double tan_diagonal = std::sqrt(36.0 * 36 + 24 * 24) / 100;
  EXPECT_NEAR(s.camera.perspective().fov(), 2 * std::atan(tan_diagonal * 768 / 960) * 180 / M_PI, 1e-4);
  EXPECT_FLOAT_EQ(s.camera.perspective().near_clip(), 1e-2f);
  EXPECT_EQ(s.sampler.sample_count, 4);
  EXPECT_EQ(s.sampler.kind, SamplerKind::kIndependent);
  EXPECT_EQ(s.filter.kind(), ReconstructionFilter::Kind::kGaussian);
  EXPECT_FLOAT_EQ(s.filter.radius(), 2.0f);
  EXPECT_STREQ(s.integrator->name(), "path");
}

TEST(MitsubaScene, SensorsFilmsAndIntegratorsReachTheirObjects) {
  TempDir dir;
  const auto sensor = [](const std::string& type, const std::string& inner) {
    return "<sensor type=\"" + type + "\">" + inner +
           R"(<film type="hdrfilm"><integer name="width" value="20"/><integer name="height" value="10"/>
  <integer name="crop_offset_x" value="4"/><integer name="crop_width" value="8"/>
  <string name="pixel_format" value="rgba"/><rfilter type="lanczos"/></film></sensor>)";
  };
  Scene thin = LoadMitsubaWithQuad(dir, sensor("thinlens", R"(<float name="aperture_radius" value="0.1"/>
  <float name="focus_distance" value="3"/>)") + R"(<integrator type="moment"><integrator type="ptracer" name="pt"/></integrator>)");
  EXPECT_EQ(thin.camera.kind(), CameraKind::kThinLens);
  EXPECT_EQ(thin.film.pixel_format, PixelFormat::kRgba);
  EXPECT_EQ(thin.film.CropWindow(20, 10), (PixelWindow{4, 0, 12, 10}));
  EXPECT_EQ(thin.filter.kind(), ReconstructionFilter::Kind::kLanczos);
  EXPECT_STREQ(thin.integrator->name(), "moment");
  Scene ortho = LoadMitsubaWithQuad(dir, sensor("orthographic", ""));
  EXPECT_EQ(ortho.camera.kind(), CameraKind::kOrthographic);
  ExpectErrorWith([&] { LoadMitsubaWithQuad(dir, sensor("orthographic", R"(<float name="fov" value="30"/>)")); },
                  dir.File("m.xml") + ":2:", "'fov' is not a parameter");
  ExpectErrorWith([&] { LoadMitsubaWithQuad(dir, sensor("perspective", R"(<float name="fov" value="30"/><string name="focal_length" value="35mm"/>)")); },
                  dir.File("m.xml") + ":2:", "fov or focal_length, not both");
}

TEST(MitsubaScene, SamplersMapOntoTheSamplerFamily) {
  TempDir dir;
  auto sampler = [&](const std::string& inner) {
    return LoadMitsubaWithQuad(dir, "<sensor type=\"perspective\">" + inner + "</sensor>").sampler;
  };
  const SamplerDesc mj = sampler(R"(<sampler type="multijitter"><integer name="sample_count" value="10"/>
  <boolean name="jitter" value="false"/><integer name="seed" value="7"/></sampler>)");
  EXPECT_EQ(mj.kind, SamplerKind::kMultijitter);
  EXPECT_EQ(mj.sample_count, 10);
  EXPECT_FALSE(mj.jitter);
  EXPECT_EQ(mj.seed, 7u);
  EXPECT_EQ(sampler(R"(<sampler type="orthogonal"><integer name="strength" value="3"/></sampler>)").strength, 3);
  EXPECT_EQ(sampler(R"(<sampler type="ldsampler"/>)").kind, SamplerKind::kLdsampler);
  EXPECT_EQ(sampler(R"(<sampler type="zsobol"/>)").kind, SamplerKind::kZSobol);
  ExpectErrorWith([&] { sampler(R"(<sampler type="ldsampler"><boolean name="jitter" value="true"/></sampler>)"); },
                  dir.File("m.xml") + ":2:", "'jitter' is not a parameter");
  ExpectErrorWith([&] { sampler(R"(<sampler type="halton"/>)"); }, dir.File("m.xml") + ":2:",
                  "unknown sampler type 'halton'");
}

TEST(MitsubaScene, FovAxisConvertsToTheHorizontalFov) {
  TempDir dir;
  auto fov = [&](const std::string& axis, int w, int h) {
    return LoadMitsubaWithQuad(dir, "<sensor type=\"perspective\"><float name=\"fov\" value=\"30\"/><string name=\"fov_axis\" value=\"" +
                                axis + "\"/><film type=\"hdrfilm\"><integer name=\"width\" value=\"" + std::to_string(w) +
                                "\"/><integer name=\"height\" value=\"" + std::to_string(h) + "\"/></film></sensor>")
        .camera.perspective().fov();
  };
  const double t = std::tan(15 * M_PI / 180);
  auto deg = [](double tan_half) { return 2 * std::atan(tan_half) * 180 / M_PI; };
  EXPECT_NEAR(fov("x", 200, 100), 30, 1e-4);
  EXPECT_NEAR(fov("y", 200, 100), deg(t * 2), 1e-4);
  EXPECT_NEAR(fov("diagonal", 200, 100), deg(t * 200 / std::sqrt(200.0 * 200 + 100 * 100)), 1e-4);
  EXPECT_NEAR(fov("smaller", 200, 100), deg(t * 2), 1e-4);  // the smaller side is y
  EXPECT_NEAR(fov("larger", 200, 100), 30, 1e-4);
  EXPECT_NEAR(fov("smaller", 100, 200), 30, 1e-4);
  EXPECT_NEAR(fov("larger", 100, 200), deg(t * 0.5), 1e-4);
}

TEST(MitsubaScene, ParametersReachTheObjects) {
  TempDir dir;
  Scene s = LoadMitsubaWithQuad(dir, std::string(kSensor) + R"(
<default name="r" value="0.25"/>
<bsdf type="twosided" id="white"><bsdf type="diffuse"><float name="reflectance" value="$r"/></bsdf></bsdf>
<shape type="obj"><string name="filename" value="quad.obj"/><ref id="white"/>
  <emitter type="area"><rgb name="radiance" value="1, 2, 3"/></emitter></shape>
<shape type="cube"><bsdf type="dielectric"><string name="int_ior" value="water"/></bsdf></shape>
<shape type="rectangle"><bsdf type="roughconductor"><string name="distribution" value="ggx"/>
  <float name="alpha" value="0.3"/></bsdf></shape>
<emitter type="point"><rgb name="intensity" value="2"/><point name="position" value="1, 2, 3"/></emitter>)",
                         {{"r", "0.75"}});
  ASSERT_EQ(s.meshes.size(), 3u);
  EXPECT_EQ(s.meshes[1].TriangleCount(), 12u);
  EXPECT_EQ(s.meshes[2].TriangleCount(), 2u);
  EXPECT_EQ(s.bsdfs[0].type, BsdfType::kDiffuse);
  EXPECT_TRUE(s.bsdfs[0].two_sided);
  EXPECT_EQ(s.bsdfs[0].albedo.value, Vec3(0.75f));  // -D beat the default
  EXPECT_EQ(s.bsdfs[1].type, BsdfType::kDielectric);
  EXPECT_FLOAT_EQ(s.bsdfs[1].int_ior, 1.333f);
  EXPECT_EQ(s.bsdfs[2].type, BsdfType::kMitsubaRoughConductor);
  EXPECT_EQ(s.bsdfs[2].distribution, MicrofacetType::kGgx);
  EXPECT_FLOAT_EQ(s.bsdfs[2].alpha_u.value.x, 0.3f);
  EXPECT_FLOAT_EQ(s.bsdfs[2].alpha_v.value.x, 0.3f);
  ASSERT_EQ(s.emitters.size(), 2u);
  EXPECT_EQ(s.emitters[0].type, EmitterType::kArea);
  EXPECT_EQ(s.emitters[0].radiance, Vec3(1, 2, 3));
  EXPECT_EQ(s.emitters[0].mesh, 0u);
  EXPECT_EQ(s.emitters[1].type, EmitterType::kPoint);
  EXPECT_EQ(s.emitters[1].position, Vec3(1, 2, 3));
  // Mitsuba's intensity I is lanes' (and Nori's) power 4πI.
  EXPECT_NEAR(s.emitters[1].power.x, 8 * M_PI, 1e-4);
  EXPECT_EQ(s.TriangleCount(), 16u);
}

TEST(MitsubaScene, MeshShapesTakeMitsubasOptions) {
  TempDir dir;
  WriteFile(dir.File("tri.ply"), "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                 "property float z\nproperty float u\nproperty float v\nelement face 2\n"
                                 "property list uchar int vertex_indices\nend_header\n"
                                 "0 0 0 0 0.25\n1 0 0 1 0.25\n1 1 0 1 1\n0 1 1 0 1\n3 0 1 2\n3 0 2 3\n");
  WriteFile(dir.File("tri.obj"), "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0.25\nvt 1 0.25\nvt 1 1\nf 1/1 2/2 3/3\n");
  Scene s = LoadMitsubaWithQuad(dir, std::string(kSensor) + R"(
<shape type="ply"><string name="filename" value="tri.ply"/></shape>
<shape type="ply"><string name="filename" value="tri.ply"/><boolean name="face_normals" value="true"/></shape>
<shape type="obj"><string name="filename" value="tri.obj"/></shape>
<shape type="obj"><string name="filename" value="tri.obj"/><boolean name="flip_tex_coords" value="false"/></shape>)");
  ASSERT_EQ(s.meshes.size(), 4u);
  // Mitsuba smooths a mesh that has no normals, unless face_normals.
  EXPECT_TRUE(s.meshes[0].HasNormals());
  EXPECT_FALSE(s.meshes[1].HasNormals());
  // lanes' textures put v = 0 at the bottom row, Mitsuba's at the top: lanes flips where Mitsuba
  // does not (its ply by default, its obj when flip_tex_coords is false).
  EXPECT_FLOAT_EQ(s.meshes[0].v[0], 0.75f);
  EXPECT_FLOAT_EQ(s.meshes[2].v[0], 0.25f);
  EXPECT_FLOAT_EQ(s.meshes[3].v[0], 0.75f);
}

TEST(MitsubaScene, AnalyticShapesAndTheirEmitters) {
  TempDir dir;
  Scene s = LoadMitsubaWithQuad(dir, std::string(kSensor) + R"(
<shape type="sphere"><point name="center" value="1, 2, 3"/><float name="radius" value="0.5"/>
  <emitter type="area"><rgb name="radiance" value="4"/></emitter></shape>
<shape type="obj"><string name="filename" value="quad.obj"/></shape>
<shape type="disk"><transform name="to_world"><scale value="2"/></transform><bsdf type="conductor"/></shape>
<shape type="cylinder"><point name="p1" value="0, 0, 3"/><float name="radius" value="0.25"/></shape>)");
  ASSERT_EQ(s.shapes.size(), 3u);
  ASSERT_EQ(s.meshes.size(), 1u);
  const BBox sphere = s.shapes[0].Bounds();
  EXPECT_NEAR(sphere.min.x, 0.5f, 1e-5f);
  EXPECT_NEAR(sphere.max.z, 3.5f, 1e-5f);
  EXPECT_NEAR(s.shapes[1].SurfaceArea(), 4 * M_PI, 1e-4);
  EXPECT_NEAR(s.shapes[2].SurfaceArea(), 2 * M_PI * 0.25 * 3, 1e-4);
  // The BSDFs are per object, meshes first: the quad's default diffuse, then the shapes'.
  ASSERT_EQ(s.bsdfs.size(), 4u);
  EXPECT_EQ(s.bsdfs[0].type, BsdfType::kDiffuse);
  EXPECT_EQ(s.bsdfs[2].type, BsdfType::kConductor);  // material "none": a perfect reflector
  ASSERT_EQ(s.emitters.size(), 1u);
  EXPECT_EQ(s.emitters[0].shape, 0);
  ExpectErrorWith([&] { LoadMitsubaWithQuad(dir, std::string(kSensor) + R"(<shape type="sphere">
  <transform name="to_world"><scale x="2"/></transform></shape>)"); }, dir.File("m.xml") + ":3:", "sphere");
}

TEST(MitsubaScene, DiffuseSphereUnderAConstantSkyReflectsRhoTimesTheSky) {
  // A convex surface sees only the sky: L = rho * L_sky after one bounce, exactly, at any depth.
  TempDir dir;
  Scene s = LoadMitsubaWithQuad(dir, R"(<integrator type="path"/>
<sensor type="perspective"><float name="fov" value="20"/>
  <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
  <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/><rfilter type="box"/></film></sensor>
<shape type="sphere"><bsdf type="diffuse"><float name="reflectance" value="0.5"/></bsdf></shape>
<emitter type="constant"><float name="radiance" value="2"/></emitter>)");
  s.BuildAccel();
  const RenderResult r = Render(s, RenderOptions{});
  // The centre 4x4 pixels lie well inside the sphere's disk (radius ~0.23 of the frame's
  // half-width), the corners well outside it.
  double sphere = 0;
  for (int y = 6; y < 10; ++y)
    for (int x = 6; x < 10; ++x) sphere += r.rgb[(y * 16 + x) * 3 + 1];
  sphere /= 16;
  EXPECT_NEAR(sphere, 1.0, 0.03);  // 16 pixels x 64 cosine-weighted samples, rho*L = 1
  EXPECT_FLOAT_EQ(r.rgb[1], 2.0f);  // the sky itself
}

TEST(MitsubaScene, TheBundledMitsubaCornellBoxRenders) {
  const std::string path = std::string(LANES_SOURCE_DIR) + "/scenes/mitsuba-cornell/cornell.xml";
  Scene s = LoadScene(path, {{"spp", "4"}, {"res", "24"}});
  EXPECT_EQ(s.meshes.size(), 6u);
  EXPECT_EQ(s.shapes.size(), 3u);
  EXPECT_EQ(s.camera.width(), 24);
  EXPECT_EQ(s.sampler.sample_count, 4);
  s.BuildAccel();
  RenderResult images[2];
  for (int threads : {1, 2}) {
    tbb::task_arena arena(threads);
    arena.execute([&] { images[threads - 1] = Render(s, RenderOptions{}); });
  }
  ASSERT_EQ(images[0].rgb.size(), images[1].rgb.size());
  EXPECT_EQ(std::memcmp(images[0].rgb.data(), images[1].rgb.data(), images[0].rgb.size() * sizeof(float)), 0);
  double sum = 0;
  for (float v : images[0].rgb) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, 0.0f);
    sum += v;
  }
  EXPECT_GT(sum, 0.0);
}

TEST(MitsubaScene, PrimitiveMeshesFaceOutwards) {
  TempDir dir;
  Scene s = LoadMitsubaWithQuad(dir, std::string(kSensor) + R"(<shape type="cube"/>
<shape type="rectangle"><transform name="to_world"><scale z="-1"/></transform></shape>
<shape type="rectangle"><boolean name="flip_normals" value="true"/></shape>)");
  const MeshSoA& cube = s.meshes[0];
  for (size_t t = 0; t < cube.TriangleCount(); ++t) {
    const Vec3 p0 = cube.Position(cube.i0[t]), p1 = cube.Position(cube.i1[t]), p2 = cube.Position(cube.i2[t]);
    const Vec3 n = Cross(p1 - p0, p2 - p0);
    EXPECT_GT(Dot(n, (p0 + p1 + p2) * (1.0f / 3)), 0) << "triangle " << t;  // outward from the centre
  }
  for (size_t m : {1, 2}) {
    const MeshSoA& r = s.meshes[m];
    const Vec3 n = Cross(r.Position(r.i1[0]) - r.Position(r.i0[0]), r.Position(r.i2[0]) - r.Position(r.i0[0]));
    // The mirror keeps the front at the normal transform of +z, which z-scale −1 turns to −z;
    // flip_normals turns it too.
    EXPECT_LT(n.z, 0) << "mesh " << m;
  }
}

TEST(MitsubaScene, TheSameSceneAsNorisRendersTheSameImage) {
  TempDir dir;
  const std::string nori = testing::WriteCornell(dir.path(), "nori.xml", R"(<integrator type="path_mis"/>)", 40, 30, 4);
  std::string mitsuba = R"(<scene version="3.0.0">
<integrator type="path"><integer name="rr_depth" value="3"/></integrator>
<sensor type="perspective"><float name="fov" value="39.3"/><float name="near_clip" value="1e-4"/>
  <transform name="to_world"><lookat origin="2.78, 2.73, -8.0" target="2.78, 2.73, -7.99" up="0, 1, 0"/></transform>
  <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
  <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="30"/></film></sensor>
<bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.725, 0.71, 0.68"/></bsdf>
<shape type="obj"><string name="filename" value="floor.obj"/><ref id="white"/></shape>
<shape type="obj"><string name="filename" value="left.obj"/><bsdf type="diffuse"><rgb name="reflectance" value="0.63, 0.065, 0.05"/></bsdf></shape>
<shape type="obj"><string name="filename" value="right.obj"/><bsdf type="diffuse"><rgb name="reflectance" value="0.14, 0.45, 0.091"/></bsdf></shape>
<shape type="obj"><string name="filename" value="short_block.obj"/><ref id="white"/></shape>
<shape type="obj"><string name="filename" value="tall_block.obj"/><ref id="white"/></shape>
<shape type="obj"><string name="filename" value="light.obj"/><bsdf type="diffuse"><rgb name="reflectance" value="0.78"/></bsdf>
  <emitter type="area"><rgb name="radiance" value="17, 12, 4"/></emitter></shape>
</scene>)";
  WriteFile(dir.File("mitsuba.xml"), mitsuba);
  Scene a = LoadScene(nori), b = LoadScene(dir.File("mitsuba.xml"));
  a.BuildAccel();
  b.BuildAccel();
  RenderOptions options;
  options.seed = 3;
  const RenderResult ra = Render(a, options), rb = Render(b, options);
  ASSERT_EQ(ra.rgb.size(), rb.rgb.size());
  EXPECT_EQ(std::memcmp(ra.rgb.data(), rb.rgb.data(), ra.rgb.size() * sizeof(float)), 0);
  // And the comparison can fail: a different reflectance changes the image.
  const size_t at = mitsuba.find("0.63, 0.065");
  mitsuba.replace(at, 4, "0.33");
  WriteFile(dir.File("mitsuba.xml"), mitsuba);
  Scene c = LoadScene(dir.File("mitsuba.xml"));
  c.BuildAccel();
  const RenderResult rc = Render(c, options);
  EXPECT_NE(std::memcmp(ra.rgb.data(), rc.rgb.data(), ra.rgb.size() * sizeof(float)), 0);
}

/// The centre pixel of a diffuse quad (reflectance ρ) straight in front of the camera, lit by a
/// point light of intensity I at the camera, distance d: L = ρ/π · I/d² (cos θ = 1 at the centre).
float CentrePixel(const std::string& bsdf, bool flip) {
  TempDir dir;
  Scene s = LoadMitsubaWithQuad(dir, R"(<integrator type="direct"/>
<sensor type="perspective"><float name="fov" value="2"/>
  <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
  <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
  <film type="hdrfilm"><integer name="width" value="9"/><integer name="height" value="9"/><rfilter type="box"/></film></sensor>
<shape type="rectangle"><boolean name="flip_normals" value=")" + std::string(flip ? "true" : "false") + "\"/>" + bsdf + R"(</shape>
<emitter type="point"><float name="intensity" value="3"/><point name="position" value="0, 0, 4"/></emitter>)");
  s.BuildAccel();
  const RenderResult r = Render(s, RenderOptions{});
  return r.rgb[(4 * 9 + 4) * 3];
}

TEST(MitsubaScene, DiffuseQuadUnderAPointLightMatchesTheClosedForm) {
  const float expected = 0.6f / float(M_PI) * 3.0f / 16.0f;
  const std::string diffuse = R"(<bsdf type="diffuse"><float name="reflectance" value="0.6"/></bsdf>)";
  // Within the cosine's fall-off across the centre pixel (a 2-degree view, 9 pixels).
  EXPECT_NEAR(CentrePixel(diffuse, false), expected, 1e-3 * expected);
  // Seen from behind, a one-sided diffuse surface is black and a twosided one the same.
  EXPECT_EQ(CentrePixel(diffuse, true), 0.0f);
  EXPECT_NEAR(CentrePixel("<bsdf type=\"twosided\">" + diffuse + "</bsdf>", true), expected, 1e-3 * expected);
}

/// The floor's radiance under a 2x2 square light (radiance 1, facing down) at height 1, seen at
/// the point below its centre by the direct integrator with `counts` (its parameters): the mean
/// of the centre 3x3 pixels of a narrow view, and the image.
float FloorUnderSquareLight(const std::string& counts, std::vector<float>* image = nullptr) {
  TempDir dir;
  Scene s = LoadMitsubaWithQuad(dir, "<integrator type=\"direct\">" + counts + R"(</integrator>
<sensor type="perspective"><float name="fov" value="1"/>
  <transform name="to_world"><lookat origin="0, 0.5, 0" target="0, 0, 0" up="0, 0, 1"/></transform>
  <sampler type="independent"><integer name="sample_count" value="256"/></sampler>
  <film type="hdrfilm"><integer name="width" value="5"/><integer name="height" value="5"/><rfilter type="box"/></film></sensor>
<shape type="rectangle"><transform name="to_world"><scale value="10"/><rotate x="1" angle="-90"/></transform>
  <bsdf type="diffuse"><float name="reflectance" value="0.5"/></bsdf></shape>
<shape type="rectangle"><transform name="to_world"><rotate x="1" angle="90"/><translate y="1"/></transform>
  <emitter type="area"><float name="radiance" value="1"/></emitter></shape>)");
  s.BuildAccel();
  RenderOptions options;
  options.seed = 5;
  const RenderResult r = Render(s, options);
  if (image) *image = r.rgb;
  float sum = 0;
  for (int y = 1; y < 4; ++y)
    for (int x = 1; x < 4; ++x) sum += r.rgb[(y * 5 + x) * 3 + 1];
  return sum / 9;
}

TEST(MitsubaScene, DirectSampleCountsKeepTheEstimateUnbiased) {
  // View factor from a point to a parallel a x b rectangle with a corner above it at height 1
  // (e.g. Howell's catalogue of configuration factors, B-3), four times for the centred square;
  // the diffuse floor reflects rho · L · F.
  const double a = 1, b = 1;
  const double corner = (a / std::sqrt(1 + a * a) * std::atan(b / std::sqrt(1 + a * a)) +
                         b / std::sqrt(1 + b * b) * std::atan(a / std::sqrt(1 + b * b))) / (2 * M_PI);
  const float expected = float(0.5 * 4 * corner);
  std::vector<float> one_each, more;
  EXPECT_NEAR(FloorUnderSquareLight("", &one_each), expected, 0.01f * expected);
  EXPECT_NEAR(FloorUnderSquareLight(R"(<integer name="emitter_samples" value="4"/><integer name="bsdf_samples" value="2"/>)", &more),
              expected, 0.01f * expected);
  EXPECT_NE(one_each, more);  // the counts did change the estimate's samples
  EXPECT_NEAR(FloorUnderSquareLight(R"(<integer name="emitter_samples" value="0"/><integer name="bsdf_samples" value="4"/>)"),
              expected, 0.02f * expected);
  EXPECT_NEAR(FloorUnderSquareLight(R"(<integer name="shading_samples" value="3"/><integer name="bsdf_samples" value="0"/>)"),
              expected, 0.01f * expected);
}

TEST(MitsubaScene, HideEmittersBlacksOutEmittersSeenDirectly) {
  TempDir dir;
  const std::string body = std::string(kSensor) + R"(
<shape type="rectangle"><transform name="to_world"><scale value="10"/><translate z="5"/></transform>
  <boolean name="flip_normals" value="true"/><emitter type="area"><rgb name="radiance" value="2"/></emitter></shape>)";
  Scene shown = LoadMitsubaWithQuad(dir, "<integrator type=\"path\"/>" + body);
  Scene hidden = LoadMitsubaWithQuad(dir, "<integrator type=\"path\"><boolean name=\"hide_emitters\" value=\"true\"/></integrator>" + body);
  shown.BuildAccel();
  hidden.BuildAccel();
  // The sensor at the origin looks down +z at the light's front (flipped to face −z).
  const RenderResult a = Render(shown, RenderOptions{}), b = Render(hidden, RenderOptions{});
  float sum_a = 0, sum_b = 0;
  for (float v : a.rgb) sum_a += v;
  for (float v : b.rgb) sum_b += v;
  EXPECT_NEAR(sum_a, 2.0f * float(a.rgb.size()), 1e-3f * float(a.rgb.size()));
  EXPECT_EQ(sum_b, 0.0f);
}

TEST(MitsubaScene, AovIntegratorWritesNamedPasses) {
  TempDir dir;
  WriteFile(dir.File("aov.xml"), R"(<scene version="3.0.0">
<integrator type="aov"><string name="aovs" value="dd.y:depth, nn:sh_normal"/><integrator type="path"/></integrator>
<sensor type="perspective"><float name="fov" value="10"/>
  <film type="hdrfilm"><integer name="width" value="6"/><integer name="height" value="4"/><rfilter type="box"/></film></sensor>
<shape type="rectangle"><transform name="to_world"><scale value="10"/><translate z="3"/></transform></shape>
<emitter type="constant"/>
</scene>)");
  const auto run = testing::RunLanesBinary("render '" + dir.File("aov.xml") + "' -o '" + dir.File("out.exr") + "' --quiet");
  ASSERT_EQ(run.status, 0) << run.output;
  int w = 0, h = 0;
  const std::vector<float> depth = ReadExrChannel(dir.File("out.exr"), "dd.y.T", &w, &h);
  ASSERT_EQ(w, 6);
  ASSERT_EQ(h, 4);
  // A camera ray straight down +z meets the plane at z = 3; the others a little further.
  for (float d : depth) {
    EXPECT_GE(d, 3.0f);
    EXPECT_LT(d, 3.05f);
  }
  // The plane's normal faces +z, away from the camera.
  for (float n : ReadExrChannel(dir.File("out.exr"), "nn.Z", &w, &h)) EXPECT_FLOAT_EQ(n, 1.0f);
  WriteFile(dir.File("bad.xml"), R"(<scene version="3.0.0">
<integrator type="aov"><string name="aovs" value="p:position"/></integrator><sensor type="perspective"/></scene>)");
  const auto bad = testing::RunLanesBinary("render '" + dir.File("bad.xml") + "' --quiet");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("bad.xml:2:"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("'position' is not supported"), std::string::npos) << bad.output;
}

TEST(MitsubaScene, WhatLanesDoesNotReadIsAnError) {
  TempDir dir;
  ExpectErrorWith([&] { LoadMitsubaWithQuad(dir, std::string(kSensor) + "<shape type=\"cube\"><float name=\"radiuss\" value=\"1\"/></shape>"); },
                  dir.File("m.xml") + ":3:", "'radiuss' is not a parameter");
  ExpectErrorWith([&] { LoadMitsubaWithQuad(dir, std::string(kSensor) + "<shape type=\"torus\"/>"); }, dir.File("m.xml") + ":3:108",
                  "unknown shape type 'torus'");
  ExpectErrorWith([&] { LoadMitsubaWithQuad(dir, std::string(kSensor) + "<emitter type=\"area\"/>"); }, dir.File("m.xml") + ":3:108",
                  "must be inside the <shape>");
  ExpectErrorWith([&] { LoadMitsubaWithQuad(dir, "<integrator type=\"path\"/>"); }, dir.File("m.xml") + ":1:1", "no <sensor>");
  ExpectErrorWith([&] { LoadMitsubaWithQuad(dir, std::string(kSensor) + "<integrator type=\"bdpt\"/>"); }, dir.File("m.xml") + ":3:108",
                  "unknown integrator type 'bdpt'");
  ExpectErrorWith([&] { LoadMitsubaWithQuad(dir, std::string(kSensor) + "<shape type=\"obj\"><string name=\"filename\" value=\"none.obj\"/></shape>"); },
                  dir.File("none.obj"), "shape declared at " + dir.File("m.xml") + ":3:108");
}

}  // namespace
}  // namespace lanes
