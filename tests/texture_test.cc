// Bitmap textures: bilinear lookup with repeat wrapping and v = 0 at the bottom, EXR and PNG
// (sRGB-decoded) reading, and errors that name the scene line.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>

#include "core/error.h"
#include "io/image_io.h"
#include "render/materials/bsdf.h"
#include "render/materials/texture.h"
#include "scene/scene_node.h"
#include "scene/xml_reader.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::TempDir;
using testing::WriteFile;

/// A 2x2 image, top row first: top-left red, top-right green, bottom-left blue, bottom-right white.
RgbImage Quad() {
  RgbImage im;
  im.width = 2;
  im.height = 2;
  im.rgb = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
  return im;
}

void ExpectColor(Vec3 got, Vec3 want, float tol = 1e-5f) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
}

TEST(Texture, BilinearLookupWithRepeatAndBottomRowAtVZero) {
  const Texture t(Quad());
  // Texel centres: v = 0.25 is the bottom row.
  ExpectColor(t.Eval(Vec2(0.25f, 0.25f)), Vec3(0, 0, 1));
  ExpectColor(t.Eval(Vec2(0.75f, 0.25f)), Vec3(1, 1, 1));
  ExpectColor(t.Eval(Vec2(0.25f, 0.75f)), Vec3(1, 0, 0));
  ExpectColor(t.Eval(Vec2(0.75f, 0.75f)), Vec3(0, 1, 0));
  // Half-way between the two bottom texels.
  ExpectColor(t.Eval(Vec2(0.5f, 0.25f)), Vec3(0.5f, 0.5f, 1));
  // The centre blends all four.
  ExpectColor(t.Eval(Vec2(0.5f, 0.5f)), Vec3(0.5f, 0.5f, 0.5f));
  // Repeat: u = 0 is half-way between the right and left columns (wrapping), and whole-number
  // shifts change nothing.
  ExpectColor(t.Eval(Vec2(0.0f, 0.25f)), Vec3(0.5f, 0.5f, 1));
  ExpectColor(t.Eval(Vec2(1.25f, -0.75f)), t.Eval(Vec2(0.25f, 0.25f)));
  ExpectColor(t.Eval(Vec2(-3.75f, 2.75f)), t.Eval(Vec2(0.25f, 0.75f)));
  ExpectColor(t.Average(), Vec3(0.5f, 0.5f, 0.5f));
  // uscale 2: u = 0.125 lands on the centre of the left column.
  const Texture scaled(Quad(), Vec2(2, 1));
  ExpectColor(scaled.Eval(Vec2(0.125f, 0.25f)), Vec3(0, 0, 1));
  ExpectColor(scaled.Eval(Vec2(0.375f, 0.25f)), Vec3(1, 1, 1));
}

/// Writes 8-bit RGB bytes as a PNG with libpng directly, so the reader is tested against
/// known stored values rather than against our own writer.
void WriteRawPng(const std::string& path, int w, int h, const std::vector<unsigned char>& bytes) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = png_uint_32(w);
  png.height = png_uint_32(h);
  png.format = PNG_FORMAT_RGB;
  ASSERT_TRUE(png_image_write_to_file(&png, path.c_str(), 0, bytes.data(), 0, nullptr)) << png.message;
}

TEST(Texture, PngIsDecodedFromSrgb) {
  TempDir dir;
  const std::string path = dir.File("t.png");
  WriteRawPng(path, 2, 1, {0, 128, 255, 10, 188, 64});
  const RgbImage im = ReadPng(path);
  ASSERT_EQ(im.width, 2);
  ASSERT_EQ(im.height, 1);
  // IEC 61966-2-1: 128/255 → 0.21586, 188/255 → 0.50289, 10/255 → 10/255/12.92 (linear toe),
  // 64/255 → 0.05127.
  EXPECT_NEAR(im.rgb[0], 0.0f, 1e-7f);
  EXPECT_NEAR(im.rgb[1], 0.21586f, 1e-5f);
  EXPECT_NEAR(im.rgb[2], 1.0f, 1e-6f);
  EXPECT_NEAR(im.rgb[3], 10.0f / 255 / 12.92f, 1e-6f);
  EXPECT_NEAR(im.rgb[4], 0.50289f, 1e-5f);
  EXPECT_NEAR(im.rgb[5], 0.05127f, 1e-5f);
  EXPECT_NEAR(SrgbToLinear(LinearToSrgb(0.3f)), 0.3f, 1e-6f);
}

std::unique_ptr<SceneNode> ParseBsdf(const TempDir& dir, const std::string& body) {
  return ParseSceneText("<scene>\n" + body + "\n</scene>", dir.File("scene.xml"));
}

TEST(Texture, LoadsExrAndPngThroughTheDiffuseBsdf) {
  TempDir dir;
  WriteExr(dir.File("quad.exr"), Quad());
  WriteRawPng(dir.File("quad.png"), 2, 2, {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255});
  for (const char* file : {"quad.exr", "quad.png"}) {
    auto root = ParseBsdf(dir, std::string(R"(<bsdf type="diffuse"><texture type="bitmap" name="albedo">)") +
                                   "<string name=\"filename\" value=\"" + file +
                                   R"("/><float name="vscale" value="1"/></texture></bsdf>)");
    const Bsdf b = LoadBsdf(*root->children[0]);
    ASSERT_TRUE(b.albedo.texture) << file;
    ExpectColor(b.Albedo(Vec2(0.25f, 0.25f)), Vec3(0, 0, 1), 1e-5f);
    ExpectColor(b.Albedo(Vec2(0.75f, 0.75f)), Vec3(0, 1, 0), 1e-5f);
    // Eval and Sample see the texture too.
    ExpectColor(b.Eval(Vec3(0, 0, 1), Vec3(0, 0, 1), Vec2(0.25f, 0.75f)) * 3.14159265f, Vec3(1, 0, 0), 1e-5f);
    BsdfSample s;
    ASSERT_TRUE(b.Sample(Vec3(0, 0, 1), Vec2(0.2f, 0.3f), Vec2(0.75f, 0.25f), &s));
    ExpectColor(s.weight, Vec3(1, 1, 1), 1e-5f);
    EXPECT_TRUE(root->children[0]->children[0]->properties.UnreadNames().empty());
  }
  // The unnamed form means the albedo too.
  auto root = ParseBsdf(dir, R"(<bsdf type="diffuse"><texture type="bitmap"><string name="filename" value="quad.exr"/></texture></bsdf>)");
  EXPECT_TRUE(LoadBsdf(*root->children[0]).albedo.texture);
}

void ExpectLoadError(const TempDir& dir, const std::string& body, const std::string& where, const std::string& what) {
  try {
    auto root = ParseBsdf(dir, body);
    LoadBsdf(*root->children[0]);
    ADD_FAILURE() << "expected an error for " << body;
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("scene.xml:" + where), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  }
}

TEST(Texture, ErrorsNameTheSceneLine) {
  TempDir dir;
  ExpectLoadError(dir,
                  "<bsdf type=\"diffuse\">\n  <texture type=\"bitmap\" name=\"albedo\">\n"
                  "    <string name=\"filename\" value=\"missing.png\"/>\n  </texture>\n</bsdf>",
                  "4:5", "missing.png");
  WriteFile(dir.File("junk.png"), "this is not a png");
  ExpectLoadError(dir,
                  "<bsdf type=\"diffuse\">\n<texture type=\"bitmap\">\n<string name=\"filename\" value=\"junk.png\"/>\n"
                  "</texture></bsdf>",
                  "4:1", "cannot read texture");
  WriteFile(dir.File("image.tga"), "x");
  ExpectLoadError(dir, "<bsdf type=\"diffuse\"><texture type=\"bitmap\"><string name=\"filename\" value=\"image.tga\"/></texture></bsdf>",
                  "2:", "unsupported image format");
  ExpectLoadError(dir, "<bsdf type=\"diffuse\">\n<texture type=\"checkerboard\"/></bsdf>", "3:1", "unknown texture type");
  ExpectLoadError(dir, "<bsdf type=\"diffuse\">\n<texture type=\"bitmap\" name=\"roughness\"/></bsdf>", "3:1",
                  "no texturable parameter 'roughness'");
  ExpectLoadError(dir, "<bsdf type=\"mirror\">\n<texture type=\"bitmap\"/></bsdf>", "3:1", "cannot contain <texture>");
  ExpectLoadError(dir, "<bsdf type=\"diffuse\"><texture type=\"bitmap\">\n<string name=\"filename\" value=\"x.exr\"/>"
                       "<float name=\"uscale\" value=\"0\"/></texture></bsdf>",
                  "3:", "uscale");
  // The reader takes name only on <texture>, and still wants its type.
  try {
    ParseSceneText("<scene><bsdf type=\"diffuse\"><texture name=\"albedo\"/></bsdf></scene>", dir.File("scene.xml"));
    ADD_FAILURE() << "expected a missing-type error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing attribute 'type' on <texture>"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lanes
