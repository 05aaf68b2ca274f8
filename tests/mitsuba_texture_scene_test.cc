// Mitsuba 3's textures end to end: Mitsuba scenes (inline XML) whose BSDFs read bitmaps,
// checkerboards and PLY mesh attributes, looked up where rays would hit, against what Mitsuba
// shows there; and the errors for bad texture input, at the scene file's line.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "render/assembly/scene_loader.h"
#include "render/materials/texture.h"
#include "mitsuba_test_util.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::ExpectErrorWith;
using testing::TempDir;
using testing::WriteFile;

constexpr const char* kSensor = R"(<sensor type="perspective"><film type="hdrfilm">
  <integer name="width" value="4"/><integer name="height" value="4"/></film></sensor>)";

/// A Mitsuba scene with the 4 x 4 sensor.
Scene LoadWithSensor(const TempDir& dir, const std::string& body) {
  return testing::LoadMitsuba(dir, std::string(kSensor) + "\n" + body);
}

/// A 2 x 2 RGB PNG, top row red, green; bottom row blue, white.
void WriteQuadPng(const std::string& path) {
  const unsigned char rgb[] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = png.height = 2;
  png.format = PNG_FORMAT_RGB;
  ASSERT_TRUE(png_image_write_to_file(&png, path.c_str(), 0, rgb, 0, nullptr)) << png.message;
}

/// Where a ray would hit object `object` (a flat mesh in the z = const plane) at world (x, y):
/// its surface point from the triangle and barycentrics, as the integrators get it.
SurfacePoint HitAt(const Scene& s, uint32_t object, float x, float y) {
  const MeshSoA& m = s.meshes[object];
  for (uint32_t t = 0; t < m.TriangleCount(); ++t) {
    const Vec3 a = m.Position(m.i0[t]), b = m.Position(m.i1[t]), c = m.Position(m.i2[t]);
    const float det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    const float b1 = ((x - a.x) * (c.y - a.y) - (c.x - a.x) * (y - a.y)) / det;
    const float b2 = ((b.x - a.x) * (y - a.y) - (x - a.x) * (b.y - a.y)) / det;
    if (b1 >= 0 && b2 >= 0 && b1 + b2 <= 1) return s.Surface(s.triangle_offsets[object] + t, b1, b2);
  }
  ADD_FAILURE() << "no triangle of object " << object << " at " << x << ", " << y;
  return {};
}

Vec3 ReflectanceAt(const Scene& s, uint32_t object, float x, float y) {
  const auto& texture = s.bsdfs[object].albedo.texture;
  EXPECT_TRUE(texture);
  return texture ? texture->Eval(HitAt(s, object, x, y).TextureAt()) : Vec3(-1.0f);
}

void ExpectNear(Vec3 got, Vec3 want, float tol = 1e-3f) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
}

const Vec3 kRed(1, 0, 0), kGreen(0, 1, 0), kBlue(0, 0, 1), kWhite(1, 1, 1);

std::string Bitmap(const std::string& extra = "") {
  return R"(<bsdf type="diffuse"><texture type="bitmap" name="reflectance">
    <string name="filename" value="quad.png"/><string name="filter_type" value="nearest"/>)" + extra +
         "</texture></bsdf>";
}

TEST(MitsubaTextureScene, BitmapsShowMitsubasImageCornersOnEachShape) {
  TempDir dir;
  WriteQuadPng(dir.File("quad.png"));
  // The same quad with uvs (0,0) (1,0) (1,1) (0,1) at (-1,-1) (1,-1) (1,1) (-1,1), as Mitsuba's
  // rectangle has them, in a PLY file and in an OBJ file.
  WriteFile(dir.File("quad.ply"), "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                  "property float z\nproperty float u\nproperty float v\nelement face 1\n"
                                  "property list uchar int vertex_indices\nend_header\n"
                                  "-1 -1 0 0 0\n1 -1 0 1 0\n1 1 0 1 1\n-1 1 0 0 1\n4 0 1 2 3\n");
  WriteFile(dir.File("quad.obj"), "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                  "f 1/1 2/2 3/3 4/4\n");
  const Scene s = LoadWithSensor(dir, "<shape type=\"rectangle\">" + Bitmap() + "</shape>\n<shape type=\"ply\">"
                                       "<string name=\"filename\" value=\"quad.ply\"/>" + Bitmap() + "</shape>\n"
                                       "<shape type=\"obj\"><string name=\"filename\" value=\"quad.obj\"/>" +
                                       Bitmap() + "</shape>");
  // Mitsuba: uv (0, 0) at (-1, -1), and v = 0 is the image's top row. So the rectangle and the
  // PLY (which Mitsuba reads unflipped) show the top row along y = -1.
  for (uint32_t object : {0u, 1u}) {
    ExpectNear(ReflectanceAt(s, object, -0.5f, -0.5f), kRed);
    ExpectNear(ReflectanceAt(s, object, 0.5f, -0.5f), kGreen);
    ExpectNear(ReflectanceAt(s, object, -0.5f, 0.5f), kBlue);
    ExpectNear(ReflectanceAt(s, object, 0.5f, 0.5f), kWhite);
  }
  // Mitsuba's obj flips v by default (flip_tex_coords), so the OBJ shows the image upright.
  ExpectNear(ReflectanceAt(s, 2, -0.5f, -0.5f), kBlue);
  ExpectNear(ReflectanceAt(s, 2, 0.5f, 0.5f), kGreen);
}

TEST(MitsubaTextureScene, ShapesUvsAreMitsubas) {
  TempDir dir;
  WriteQuadPng(dir.File("quad.png"));
  const Scene s = LoadWithSensor(dir, "<shape type=\"sphere\">" + Bitmap() + "</shape>");
  // The sphere's hit parameters are Mitsuba's uv (phi / 2 pi, theta / pi): theta = 0 (the +z
  // pole) is v = 0, the top row.
  const uint32_t prim = uint32_t(s.TriangleCount());
  const auto at = [&](float u, float v) { return s.bsdfs[0].albedo.texture->Eval(s.Surface(prim, u, v).TextureAt()); };
  ExpectNear(at(0.1f, 0.1f), kRed);
  ExpectNear(at(0.6f, 0.1f), kGreen);
  ExpectNear(at(0.1f, 0.9f), kBlue);
}

TEST(MitsubaTextureScene, WrapModesAndToUvReachTheLookup) {
  TempDir dir;
  WriteQuadPng(dir.File("quad.png"));
  // to_uv scales uv by 2: the rectangle's (-0.25, -0.75) is uv (0.375, 0.125), then
  // (0.75, 0.25): green; its (0.25, -0.75) is (1.25, 0.25): repeat shows red, mirror green,
  // clamp green.
  const std::string scale = R"(<transform name="to_uv"><scale x="2" y="2"/></transform>)";
  const Scene s = LoadWithSensor(
      dir, "<shape type=\"rectangle\">" + Bitmap(scale) + "</shape>\n<shape type=\"rectangle\">" +
               Bitmap(scale + R"(<string name="wrap_mode" value="mirror"/>)") + "</shape>\n<shape type=\"rectangle\">" +
               Bitmap(scale + R"(<string name="wrap_mode" value="clamp"/><boolean name="raw" value="true"/>
                 <string name="format" value="variant"/><boolean name="accel" value="false"/>)") + "</shape>");
  for (uint32_t object : {0u, 1u, 2u}) ExpectNear(ReflectanceAt(s, object, -0.25f, -0.75f), kGreen);
  ExpectNear(ReflectanceAt(s, 0, 0.25f, -0.75f), kRed);
  ExpectNear(ReflectanceAt(s, 1, 0.25f, -0.75f), kGreen);
  ExpectNear(ReflectanceAt(s, 2, 0.25f, -0.75f), kGreen);
}

TEST(MitsubaTextureScene, CheckerboardCellsFollowMitsubasUv) {
  TempDir dir;
  WriteQuadPng(dir.File("quad.png"));
  const Scene s = LoadWithSensor(dir, R"(<shape type="rectangle"><bsdf type="diffuse">
  <texture type="checkerboard" name="reflectance"><rgb name="color0" value="1, 0, 0"/>
    <texture type="bitmap" name="color1"><string name="filename" value="quad.png"/>
      <string name="filter_type" value="nearest"/></texture>
    <transform name="to_uv"><scale x="2" y="2"/></transform></texture></bsdf></shape>
  <shape type="rectangle"><bsdf type="diffuse"><texture type="checkerboard" name="reflectance"/></bsdf></shape>)");
  // (-0.75, -0.75) is uv (0.125, 0.125), scaled (0.25, 0.25): color0.
  ExpectNear(ReflectanceAt(s, 0, -0.75f, -0.75f), kRed);
  // (0.25, -0.75) is (1.25, 0.25) after to_uv: color0 again; (0.25, -0.25) is (1.25, 0.75):
  // color1, the bitmap at the point's own uv (0.625, 0.375), green; (-0.25, 0.25) is
  // (0.75, 1.25): color1, the bitmap at (0.375, 0.625), blue.
  ExpectNear(ReflectanceAt(s, 0, 0.25f, -0.75f), kRed);
  ExpectNear(ReflectanceAt(s, 0, 0.25f, -0.25f), kGreen);
  ExpectNear(ReflectanceAt(s, 0, -0.25f, 0.25f), kBlue);
  // Mitsuba's defaults: 0.4 where u and v agree, 0.2 elsewhere.
  ExpectNear(ReflectanceAt(s, 1, -0.5f, -0.5f), Vec3(0.4f));
  ExpectNear(ReflectanceAt(s, 1, 0.5f, -0.5f), Vec3(0.2f));
}

/// A square with sRGB vertex colours (red, green, blue, white), a 1-channel vertex attribute,
/// and per-face tints; its first face has zero area and is dropped.
std::string ColouredPly(int red_corner) {
  std::string rgb[4] = {"255 0 0", "0 255 0", "0 0 255", "255 255 255"};
  std::swap(rgb[0], rgb[red_corner]);
  return "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float temp_x\n"
         "element face 3\nproperty list uchar int vertex_indices\nproperty float tint_r\nproperty float tint_g\n"
         "property float tint_b\nend_header\n"
         "-1 -1 0 " + rgb[0] + " 0.5\n1 -1 0 " + rgb[1] + " 1.5\n1 1 0 " + rgb[2] + " 2.5\n-1 1 0 " + rgb[3] +
         " 3.5\n3 0 1 1 9 9 9\n3 0 1 2 0.1 0.2 0.3\n3 0 2 3 0.4 0.5 0.6\n";
}

std::string Attribute(const std::string& name, const std::string& extra = "") {
  return "<bsdf type=\"diffuse\"><texture type=\"mesh_attribute\" name=\"reflectance\"><string name=\"name\" value=\"" +
         name + "\"/>" + extra + "</texture></bsdf>";
}

TEST(MitsubaTextureScene, MeshAttributesComeFromEachShapesOwnPly) {
  TempDir dir;
  WriteFile(dir.File("a.ply"), ColouredPly(0));
  WriteFile(dir.File("b.ply"), ColouredPly(2));  // red at corner 2 instead
  testing::QuietWarnings quiet;
  const Scene s = LoadWithSensor(dir, R"(<bsdf type="diffuse" id="shared"><texture type="mesh_attribute" name="reflectance">
    <string name="name" value="vertex_color"/></texture></bsdf>
  <shape type="ply"><string name="filename" value="a.ply"/><ref id="shared"/></shape>
  <shape type="ply"><string name="filename" value="b.ply"/><ref id="shared"/></shape>
  <shape type="ply"><string name="filename" value="a.ply"/>)" + Attribute("face_tint_color", R"(<float name="scale" value="2"/>)") +
                                       R"(</shape>
  <shape type="ply"><string name="filename" value="a.ply"/>)" + Attribute("vertex_temp") + "</shape>");
  ASSERT_EQ(s.meshes[0].TriangleCount(), 2u);
  // At a corner, the corner's colour; uchar 255 is 1 after sRGB decoding.
  ExpectNear(ReflectanceAt(s, 0, -1.0f, -1.0f), kRed);
  ExpectNear(ReflectanceAt(s, 0, 1.0f, 1.0f), kBlue);
  ExpectNear(ReflectanceAt(s, 1, -1.0f, -1.0f), kBlue);  // the shared BSDF reads b.ply's colours
  ExpectNear(ReflectanceAt(s, 1, 1.0f, 1.0f), kRed);
  // Between corners 0 and 1 (red, green) half of each.
  ExpectNear(ReflectanceAt(s, 0, 0.0f, -1.0f), Vec3(0.5f, 0.5f, 0));
  // Face tints times 2, the dropped face's skipped: triangle (0, 1, 2) then (0, 2, 3).
  ExpectNear(ReflectanceAt(s, 2, 0.5f, -0.5f), Vec3(0.2f, 0.4f, 0.6f));
  ExpectNear(ReflectanceAt(s, 2, -0.5f, 0.5f), Vec3(0.8f, 1.0f, 1.2f));
  // The 1-channel attribute, interpolated, as grey: at (0, 0) half-way between corners 0 and 2.
  ExpectNear(ReflectanceAt(s, 3, 0.0f, 0.0f), Vec3(1.5f));
}

TEST(MitsubaTextureScene, ShapegroupMeshesReadTheirOwnAttributes) {
  TempDir dir;
  WriteFile(dir.File("a.ply"), ColouredPly(0));
  WriteFile(dir.File("b.ply"), ColouredPly(2));
  testing::QuietWarnings quiet;
  const Scene s = LoadWithSensor(dir, R"(<shape type="shapegroup" id="g">
    <shape type="ply"><string name="filename" value="a.ply"/>)" + Attribute("vertex_color") + R"(</shape>
    <shape type="ply"><string name="filename" value="b.ply"/>)" + Attribute("vertex_color") + R"(</shape></shape>
  <shape type="instance"><ref id="g"/></shape>)");
  ASSERT_EQ(s.groups.size(), 1u);
  ASSERT_EQ(s.groups[0].bsdfs.size(), 2u);
  // Corner 0 of triangle 0: red in a.ply, blue in b.ply.
  const TexturePoint corner0(Vec2(), 0, Vec2(0, 0));
  ExpectNear(s.groups[0].bsdfs[0].albedo.texture->Eval(corner0), kRed);
  ExpectNear(s.groups[0].bsdfs[1].albedo.texture->Eval(corner0), kBlue);
}

void ExpectSceneError(const TempDir& dir, const std::string& body, int line, const std::string& phrase) {
  ExpectErrorWith([&] { LoadWithSensor(dir, body); }, dir.File("m.xml") + ":" + std::to_string(line) + ":", phrase);
}

TEST(MitsubaTextureScene, BadTextureInputIsAnErrorAtItsLine) {
  TempDir dir;
  WriteQuadPng(dir.File("quad.png"));
  WriteFile(dir.File("a.ply"), ColouredPly(0));
  WriteFile(dir.File("junk.png"), "not a png");
  WriteFile(dir.File("photo.jpg"), "x");
  testing::QuietWarnings quiet;
  const std::string shape = "<shape type=\"rectangle\">\n";
  // The body starts on line 4 of m.xml (after <scene> and the two lines of the sensor).
  ExpectSceneError(dir, shape + Bitmap(R"(
<string name="wrap_mode" value="wrap"/>)") + "</shape>", 7, "unknown wrap_mode 'wrap' (expected 'repeat', 'mirror' or 'clamp')");
  ExpectSceneError(dir, shape + R"(<bsdf type="diffuse"><texture type="bitmap" name="reflectance">
<string name="filename" value="quad.png"/><string name="filter_type" value="trilinear"/></texture></bsdf></shape>)",
                   6, "unknown filter_type 'trilinear'");
  ExpectSceneError(dir, shape + Bitmap("\n<string name=\"format\" value=\"fp32\"/>") + "</shape>", 7, "unknown format");
  ExpectSceneError(dir, shape + R"(<bsdf type="diffuse"><texture type="bitmap" name="reflectance">
<string name="filename" value="missing.png"/></texture></bsdf></shape>)", 6, "no such file");
  ExpectSceneError(dir, shape + R"(<bsdf type="diffuse"><texture type="bitmap" name="reflectance">
<string name="filename" value="junk.png"/></texture></bsdf></shape>)", 6, "cannot read texture");
  ExpectSceneError(dir, shape + R"(<bsdf type="diffuse"><texture type="bitmap" name="reflectance">
<string name="filename" value="photo.jpg"/></texture></bsdf></shape>)", 6, "unsupported image format '.jpg'");
  ExpectSceneError(dir, shape + R"(<bsdf type="diffuse"><texture type="bitmap" name="reflectance">
<string name="filename" value="quad.png"/><float name="uscale" value="2"/></texture></bsdf></shape>)", 6,
                   "'uscale' is not a parameter");
  ExpectSceneError(dir, shape + R"(<bsdf type="diffuse">
<texture type="noise" name="reflectance"/></bsdf></shape>)", 6, "unknown texture type 'noise'");
  // mesh_attribute: the mesh must have the attribute, the shape must be a mesh, the name must
  // say vertex_ or face_.
  ExpectSceneError(dir, R"(<shape type="ply"><string name="filename" value="a.ply"/>
<bsdf type="diffuse"><texture type="mesh_attribute" name="reflectance">
<string name="name" value="vertex_normal"/></texture></bsdf></shape>)",
                   6, "has no attribute 'vertex_normal' (it has vertex_color, vertex_temp, face_tint_color)");
  ExpectSceneError(dir, "<shape type=\"rectangle\">\n" + Attribute("vertex_color") + "</shape>", 5,
                   "has no attribute 'vertex_color' (it has none)");
  ExpectSceneError(dir, "<shape type=\"sphere\">\n" + Attribute("vertex_color") + "</shape>", 5, "is no mesh");
  ExpectSceneError(dir, "<shape type=\"ply\"><string name=\"filename\" value=\"a.ply\"/>\n" + Attribute("color") +
                            "</shape>", 5, "invalid mesh attribute name 'color'");
}

}  // namespace
}  // namespace lanes
