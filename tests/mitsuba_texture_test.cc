// Mitsuba 3's textures in isolation: the bitmap's filtering and wrap modes against
// hand-computed values on a tiny image, to_uv, sRGB and raw decoding of PNGs, half-precision
// storage, the checkerboard's pattern, and batched lookups equal to one-at-a-time ones.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <vector>

#include "core/transform.h"
#include "io/image_io.h"
#include "render/materials/texture.h"
#include "render/materials/texture_param.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::TempDir;

/// 4 x 2 grey texels, top row first: 0 1 2 3 / 4 5 6 7 (exact sums at every test point: the
/// sizes are powers of two).
BitmapImage Ramp() {
  BitmapImage im;
  im.width = 4;
  im.height = 2;
  im.channels = 1;
  for (int i = 0; i < 8; ++i) im.texels.push_back(float(i));
  return im;
}

BitmapTexture RampTexture(FilterType filter, WrapMode wrap, UvTransform to_uv = {}) {
  return BitmapTexture(Ramp(), filter, wrap, to_uv);
}

/// The texture seen through lanes' uv (v flipped), at Mitsuba's uv (u, v).
float AtMitsubaUv(const Texture& t, float u, float v) { return t.Eval(TexturePoint(Vec2(u, 1.0f - v))).x; }

TEST(MitsubaBitmap, WrapTexelFollowsDrJit) {
  // n = 4: repeat tiles 0 1 2 3; mirror runs ... 0 1 2 3 | 3 2 1 0 | 0 1 2 3 | 3 2 1 0 | 0 ...
  // with tile 0 at [0, 4).
  const int64_t xs[] = {-9, -8, -5, -4, -2, -1, 0, 3, 4, 6, 7, 8, 12};
  const int64_t repeat[] = {3, 0, 3, 0, 2, 3, 0, 3, 0, 2, 3, 0, 0};
  const int64_t mirror[] = {0, 0, 3, 3, 1, 0, 0, 3, 3, 1, 0, 0, 3};
  const int64_t clamp[] = {0, 0, 0, 0, 0, 0, 0, 3, 3, 3, 3, 3, 3};
  for (size_t i = 0; i < std::size(xs); ++i) {
    EXPECT_EQ(WrapTexel(xs[i], 4, WrapMode::kRepeat), repeat[i]) << xs[i];
    EXPECT_EQ(WrapTexel(xs[i], 4, WrapMode::kMirror), mirror[i]) << xs[i];
    EXPECT_EQ(WrapTexel(xs[i], 4, WrapMode::kClamp), clamp[i]) << xs[i];
  }
}

TEST(MitsubaBitmap, NearestTakesTheTexelThePointFallsIn) {
  const BitmapTexture repeat = RampTexture(FilterType::kNearest, WrapMode::kRepeat);
  // v = 0 is the top row; texel (floor(4u), floor(2v)).
  EXPECT_EQ(repeat.Eval(Vec2(0.1f, 0.1f)).x, 0.0f);
  EXPECT_EQ(repeat.Eval(Vec2(0.3f, 0.75f)).x, 5.0f);
  EXPECT_EQ(repeat.Eval(Vec2(0.99f, 0.6f)).x, 7.0f);
  EXPECT_EQ(repeat.Eval(Vec2(0.5f, 0.5f)).x, 6.0f);  // on an edge: the texel to the right and below
  // Outside [0, 1]: u = 1 is texel 4, u = -0.1 texel -1, u = 1.6 texel 6, u = -1.2 texel -5.
  const float us[] = {1.0f, -0.1f, 1.6f, -1.2f};
  const float repeat_want[] = {0, 3, 2, 3}, mirror_want[] = {3, 0, 1, 3}, clamp_want[] = {3, 0, 3, 0};
  const BitmapTexture mirror = RampTexture(FilterType::kNearest, WrapMode::kMirror);
  const BitmapTexture clamp = RampTexture(FilterType::kNearest, WrapMode::kClamp);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(repeat.Eval(Vec2(us[i], 0.25f)).x, repeat_want[i]) << us[i];
    EXPECT_EQ(mirror.Eval(Vec2(us[i], 0.25f)).x, mirror_want[i]) << us[i];
    EXPECT_EQ(clamp.Eval(Vec2(us[i], 0.25f)).x, clamp_want[i]) << us[i];
  }
  // v = 1.25 is row 2: repeat row 0, mirror row 1, clamp row 1; v = -0.25 is row -1.
  EXPECT_EQ(repeat.Eval(Vec2(0.1f, 1.25f)).x, 0.0f);
  EXPECT_EQ(mirror.Eval(Vec2(0.1f, 1.25f)).x, 4.0f);
  EXPECT_EQ(clamp.Eval(Vec2(0.1f, 1.25f)).x, 4.0f);
  EXPECT_EQ(repeat.Eval(Vec2(0.1f, -0.25f)).x, 4.0f);
  EXPECT_EQ(mirror.Eval(Vec2(0.1f, -0.25f)).x, 0.0f);
  EXPECT_EQ(clamp.Eval(Vec2(0.1f, -0.25f)).x, 0.0f);
}

TEST(MitsubaBitmap, BilinearBlendsTheFourTexelCentresAround) {
  // Texel centres at u = (x + 1/2) / 4, v = (y + 1/2) / 2.
  const BitmapTexture repeat = RampTexture(FilterType::kBilinear, WrapMode::kRepeat);
  const BitmapTexture mirror = RampTexture(FilterType::kBilinear, WrapMode::kMirror);
  const BitmapTexture clamp = RampTexture(FilterType::kBilinear, WrapMode::kClamp);
  for (const BitmapTexture* t : {&repeat, &mirror, &clamp}) {
    EXPECT_EQ(t->Eval(Vec2(0.125f, 0.25f)).x, 0.0f);
    EXPECT_EQ(t->Eval(Vec2(0.625f, 0.75f)).x, 6.0f);
    EXPECT_EQ(t->Eval(Vec2(0.25f, 0.25f)).x, 0.5f);   // half-way between 0 and 1
    EXPECT_EQ(t->Eval(Vec2(0.25f, 0.5f)).x, 2.5f);    // the mean of 0, 1, 4, 5
    EXPECT_EQ(t->Eval(Vec2(0.3125f, 0.375f)).x, 1.75f);  // (x, y) = (0.75, 0.25): 0.75 + 4 * 0.25
  }
  // The left edge u = 0 is half-way between texel -1 and texel 0.
  EXPECT_EQ(repeat.Eval(Vec2(0.0f, 0.25f)).x, 1.5f);  // texels 3 and 0
  EXPECT_EQ(mirror.Eval(Vec2(0.0f, 0.25f)).x, 0.0f);  // texels 0 and 0
  EXPECT_EQ(clamp.Eval(Vec2(0.0f, 0.25f)).x, 0.0f);
  // The right edge u = 1: texels 3 and 4.
  EXPECT_EQ(repeat.Eval(Vec2(1.0f, 0.25f)).x, 1.5f);
  EXPECT_EQ(mirror.Eval(Vec2(1.0f, 0.25f)).x, 3.0f);
  EXPECT_EQ(clamp.Eval(Vec2(1.0f, 0.25f)).x, 3.0f);
  // The top edge v = 0: rows -1 and 0 at column 0.
  EXPECT_EQ(repeat.Eval(Vec2(0.125f, 0.0f)).x, 2.0f);
  EXPECT_EQ(mirror.Eval(Vec2(0.125f, 0.0f)).x, 0.0f);
  EXPECT_EQ(clamp.Eval(Vec2(0.125f, 0.0f)).x, 0.0f);
  // Far outside: x = 4u - 1/2 = -2, 6, -5 on row 0 (texel centres, so one texel each).
  const float us[] = {-0.375f, 1.625f, -1.125f, 2.125f};
  const float repeat_want[] = {2, 2, 3, 0}, mirror_want[] = {1, 1, 3, 0}, clamp_want[] = {0, 3, 0, 3};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(repeat.Eval(Vec2(us[i], 0.25f)).x, repeat_want[i]) << us[i];
    EXPECT_EQ(mirror.Eval(Vec2(us[i], 0.25f)).x, mirror_want[i]) << us[i];
    EXPECT_EQ(clamp.Eval(Vec2(us[i], 0.25f)).x, clamp_want[i]) << us[i];
  }
  // Non-finite coordinates give the mean rather than a wild index.
  EXPECT_EQ(repeat.Eval(Vec2(NAN, 0.5f)).x, 3.5f);
  EXPECT_TRUE(std::isfinite(repeat.Eval(Vec2(3e9f, -7e12f)).x));
  EXPECT_TRUE(std::isfinite(mirror.Eval(Vec2(-3e9f, 7e12f)).x));
}

TEST(MitsubaBitmap, LooksUpMitsubaUvOfLanesPoints) {
  // Through Texture, a lanes point (u, v) is Mitsuba's (u, 1 - v): row 0 is the top row.
  const Texture t(RampTexture(FilterType::kNearest, WrapMode::kRepeat));
  EXPECT_EQ(t.kind(), Texture::Kind::kBitmap);
  EXPECT_EQ(AtMitsubaUv(t, 0.1f, 0.25f), 0.0f);
  EXPECT_EQ(t.Eval(TexturePoint(Vec2(0.1f, 0.25f))).x, 4.0f);  // lanes v = 0.25 is Mitsuba's 0.75
  EXPECT_EQ(t.Average(), Vec3(3.5f));
  EXPECT_EQ(t.width(), 4);
  EXPECT_EQ(t.height(), 2);
}

TEST(MitsubaBitmap, ToUvMapsCoordinatesBeforeTheLookup) {
  // u' = 2 u + 1/8 (translate after scale), v' = v.
  const Matrix4 m = TranslateMatrix(Vec3(0.125f, 0, 0)) * ScaleMatrix(Vec3(2, 1, 1));
  const BitmapTexture t = RampTexture(FilterType::kNearest, WrapMode::kRepeat, UvTransform::FromMatrix(m));
  EXPECT_EQ(t.Eval(Vec2(0.1f, 0.25f)).x, 1.0f);  // u' = 0.325: texel 1
  EXPECT_EQ(t.Eval(Vec2(0.45f, 0.75f)).x, 4.0f);  // u' = 1.025: texel 4, repeated to 0; row 1
  // A rotation by 90 degrees about z: (u, v) -> (-v, u).
  const BitmapTexture r = RampTexture(FilterType::kNearest, WrapMode::kRepeat,
                                      UvTransform::FromMatrix(RotateMatrix(90, Vec3(0, 0, 1))));
  EXPECT_EQ(r.Eval(Vec2(0.1f, 0.3f)).x, 2.0f);  // (-0.3, 0.1): texel -2 -> 2, row 0
  // The z row and column of a 4x4 are ignored; its translation column is used.
  Matrix4 z;
  z(2, 0) = 5; z(2, 2) = 3; z(0, 2) = 7; z(1, 3) = 0.5;
  const UvTransform uv = UvTransform::FromMatrix(z);
  EXPECT_EQ(uv.Apply(Vec2(0.25f, 0.125f)).x, 0.25f);
  EXPECT_EQ(uv.Apply(Vec2(0.25f, 0.125f)).y, 0.625f);
}

TEST(MitsubaBitmap, EvalFloatIsGreyOrLuminance) {
  BitmapImage rgb;
  rgb.width = rgb.height = 2;
  rgb.texels = {1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0};
  const BitmapTexture red(rgb, FilterType::kBilinear, WrapMode::kRepeat, {});
  EXPECT_FLOAT_EQ(red.EvalFloat(Vec2(0.3f, 0.6f)), 0.212671f);
  EXPECT_EQ(RampTexture(FilterType::kNearest, WrapMode::kRepeat).EvalFloat(Vec2(0.3f, 0.75f)), 5.0f);
}

TEST(MitsubaBitmap, RoundToHalfRoundsToNearestEven) {
  EXPECT_EQ(RoundToHalf(1.0f), 1.0f);
  EXPECT_EQ(RoundToHalf(1.0f + 1.0f / 2048), 1.0f);               // half-way to 1 + 2^-10: even
  EXPECT_EQ(RoundToHalf(1.0f + 3.0f / 2048), 1.0f + 1.0f / 512);  // half-way up: even
  EXPECT_EQ(RoundToHalf(0.1f), 0.0999755859375f);
  EXPECT_EQ(RoundToHalf(-0.1f), -0.0999755859375f);
  EXPECT_EQ(RoundToHalf(65504.0f), 65504.0f);
  EXPECT_TRUE(std::isinf(RoundToHalf(65520.0f)));
  EXPECT_EQ(RoundToHalf(1e-8f), 0.0f);
  EXPECT_EQ(RoundToHalf(4e-8f), 5.9604644775390625e-08f);  // the smallest subnormal
}

/// Writes samples with libpng's simplified writer (so the reader is tested against another
/// codec than its own): `format` a PNG_FORMAT_* value, 16-bit when it has the linear flag.
template <typename T>
void WritePng(const std::string& path, int w, int h, png_uint_32 format, const std::vector<T>& samples) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = png_uint_32(w);
  png.height = png_uint_32(h);
  png.format = format;
  ASSERT_TRUE(png_image_write_to_file(&png, path.c_str(), 0, samples.data(), 0, nullptr)) << png.message;
}

double Srgb(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

TEST(MitsubaBitmap, PngIsDecodedFromSrgbUnlessRaw) {
  TempDir dir;
  const std::string rgb = dir.File("rgb.png"), rgba = dir.File("rgba.png"), grey = dir.File("grey.png"),
                    ga = dir.File("ga.png"), deep = dir.File("deep.png");
  WritePng<uint8_t>(rgb, 2, 2, PNG_FORMAT_RGB, {0, 128, 255, 10, 188, 64, 1, 2, 3, 4, 5, 6});
  WritePng<uint8_t>(rgba, 2, 2, PNG_FORMAT_RGBA, {0, 128, 255, 0, 10, 188, 64, 128, 1, 2, 3, 255, 4, 5, 6, 7});
  WritePng<uint8_t>(grey, 2, 2, PNG_FORMAT_GRAY, {128, 0, 255, 64});
  WritePng<uint8_t>(ga, 2, 2, PNG_FORMAT_GA, {128, 0, 0, 9, 255, 200, 64, 255});
  WritePng<uint16_t>(deep, 2, 2, PNG_FORMAT_LINEAR_RGB, {0, 32768, 65535, 1000, 2, 3, 4, 5, 6, 7, 8, 9});
  const SourceLocation where{"scene.xml", 3, 4};
  // sRGB, single precision: IEC 61966-2-1 of v / 255.
  const BitmapImage exact = LoadBitmapImage(rgb, false, TexelFormat::kVariant, where);
  ASSERT_EQ(exact.channels, 3);
  ASSERT_EQ(exact.texels.size(), 12u);
  EXPECT_NEAR(exact.texels[1], Srgb(128 / 255.0), 1e-6);
  EXPECT_NEAR(exact.texels[3], 10 / 255.0 / 12.92, 1e-7);
  EXPECT_FLOAT_EQ(exact.texels[2], 1.0f);
  // Alpha is dropped, not composited: the RGB of RGBA is that of RGB.
  const BitmapImage no_alpha = LoadBitmapImage(rgba, false, TexelFormat::kVariant, where);
  EXPECT_EQ(no_alpha.channels, 3);
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(no_alpha.texels[i], exact.texels[i]) << i;
  // Mitsuba's "auto" stores an 8-bit image in half precision.
  const BitmapImage half = LoadBitmapImage(rgb, false, TexelFormat::kAuto, where);
  EXPECT_EQ(half.texels[1], RoundToHalf(exact.texels[1]));
  EXPECT_NE(half.texels[1], exact.texels[1]);
  // raw: v / 255 itself.
  const BitmapImage raw = LoadBitmapImage(rgb, true, TexelFormat::kVariant, where);
  EXPECT_FLOAT_EQ(raw.texels[1], 128 / 255.0f);
  EXPECT_FLOAT_EQ(raw.texels[4], 188 / 255.0f);
  // Grey, with or without alpha, stays one channel.
  for (const std::string& file : {grey, ga}) {
    const BitmapImage g = LoadBitmapImage(file, false, TexelFormat::kVariant, where);
    ASSERT_EQ(g.channels, 1) << file;
    ASSERT_EQ(g.texels.size(), 4u) << file;
    EXPECT_NEAR(g.texels[0], Srgb(128 / 255.0), 1e-6) << file;
    EXPECT_EQ(g.texels[1], 0.0f) << file;
    EXPECT_FLOAT_EQ(g.texels[2], 1.0f) << file;
  }
  // 16-bit samples are v / 65535, sRGB-decoded too (Mitsuba ignores the file's gAMA).
  const BitmapImage d = LoadBitmapImage(deep, false, TexelFormat::kVariant, where);
  EXPECT_NEAR(d.texels[1], Srgb(32768 / 65535.0), 1e-6);
  EXPECT_NEAR(d.texels[3], 1000 / 65535.0 / 12.92, 1e-8);
  EXPECT_FLOAT_EQ(LoadBitmapImage(deep, true, TexelFormat::kVariant, where).texels[1], 32768 / 65535.0f);
}

TEST(MitsubaBitmap, ExrIsLinearAndTinyImagesWiden) {
  TempDir dir;
  RgbImage one;
  one.width = 1;
  one.height = 3;
  one.rgb = {0.25f, 2.5f, 0.1f, 1, 2, 3, 4, 5, 6};
  WriteExr(dir.File("column.exr"), one);
  testing::QuietWarnings quiet;
  const BitmapImage im = LoadBitmapImage(dir.File("column.exr"), false, TexelFormat::kAuto, {});
  ASSERT_EQ(im.width, 2);
  ASSERT_EQ(im.height, 3);
  // Values as stored (above 1, not rounded to half), the column repeated.
  const float want[] = {0.25f, 2.5f, 0.1f, 0.25f, 2.5f, 0.1f};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(im.texels[size_t(i)], want[i]) << i;
  EXPECT_EQ(im.texels[6], 1.0f);
  EXPECT_EQ(LoadBitmapImage(dir.File("column.exr"), false, TexelFormat::kFp16, {}).texels[2], RoundToHalf(0.1f));
}

TEST(MitsubaCheckerboard, Color0WhereBothFractionsAreOnTheSameSideOfAHalf) {
  CheckerboardTexture c;
  c.color0 = std::make_shared<const Texture>(Vec3(0.4f));
  c.color1 = std::make_shared<const Texture>(Vec3(0.2f));
  const Texture t(c);
  const struct { float u, v; bool zero; } cases[] = {
      {0.25f, 0.25f, true},  {0.75f, 0.25f, false}, {0.75f, 0.75f, true}, {0.25f, 0.75f, false},
      {0.5f, 0.5f, true},    {0.5f, 0.75f, false},  {-0.25f, 0.25f, false}, {-0.25f, -0.25f, true},
      {1.25f, 2.25f, true},  {3.75f, -1.75f, false},
  };
  for (const auto& k : cases) {
    EXPECT_EQ(CheckerboardShowsColor0(Vec2(k.u, k.v)), k.zero) << k.u << ", " << k.v;
    EXPECT_FLOAT_EQ(AtMitsubaUv(t, k.u, k.v), k.zero ? 0.4f : 0.2f) << k.u << ", " << k.v;
    // Mitsuba's scalar lookup swaps the colours.
    EXPECT_FLOAT_EQ(t.EvalFloat(TexturePoint(Vec2(k.u, 1.0f - k.v))), k.zero ? 0.2f : 0.4f);
  }
  EXPECT_FLOAT_EQ(t.Average().x, 0.3f);
  // to_uv scales the cells: u' = 2u.
  c.to_uv = UvTransform::FromMatrix(ScaleMatrix(Vec3(2, 1, 1)));
  const Texture scaled(c);
  EXPECT_FLOAT_EQ(AtMitsubaUv(scaled, 0.3f, 0.125f), 0.2f);
  EXPECT_FLOAT_EQ(AtMitsubaUv(scaled, 0.2f, 0.125f), 0.4f);
  // A colour may itself be a texture, looked up at the same point.
  c.to_uv = {};
  c.color1 = std::make_shared<const Texture>(RampTexture(FilterType::kNearest, WrapMode::kRepeat));
  const Texture nested(c);
  EXPECT_EQ(AtMitsubaUv(nested, 0.75f, 0.25f), 3.0f);
}

TEST(MitsubaTexture, BatchedLookupsEqualSingleOnes) {
  std::vector<TexturePoint> points;
  for (int i = 0; i < 97; ++i)
    points.emplace_back(Vec2(-1.3f + 0.0371f * float(i), 2.1f - 0.0533f * float(i)), uint32_t(i % 2), Vec2(0.2f, 0.3f));
  RgbImage nori;
  nori.width = 3;
  nori.height = 2;
  nori.rgb = {1, 2, 3, 4, 5, 6, 7, 8, 9, 0.5f, 0.25f, 0.125f, 3, 2, 1, 0, 0, 1};
  CheckerboardTexture c;
  c.color0 = std::make_shared<const Texture>(Vec3(0.4f));
  c.color1 = std::make_shared<const Texture>(RampTexture(FilterType::kBilinear, WrapMode::kMirror));
  auto data = std::make_shared<MeshAttributeData>();
  data->corners = {0, 1, 2, 2, 1, 3};
  data->attributes.push_back({"vertex_color", 3, false, {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1}});
  const Texture textures[] = {
      Texture(Vec3(0.7f)),
      Texture(nori, Vec2(2, 3)),
      Texture(RampTexture(FilterType::kBilinear, WrapMode::kRepeat)),
      Texture(RampTexture(FilterType::kNearest, WrapMode::kClamp)),
      Texture(c),
      Texture(MeshAttributeTexture(data, 0, 2.0f)),
  };
  for (const Texture& t : textures) {
    std::vector<Vec3> out(points.size());
    t.EvalBatch(points, out);
    for (size_t i = 0; i < points.size(); ++i) {
      const Vec3 one = t.Eval(points[i]);
      EXPECT_EQ(out[i].x, one.x) << int(t.kind()) << " " << i;
      EXPECT_EQ(out[i].y, one.y) << int(t.kind()) << " " << i;
      EXPECT_EQ(out[i].z, one.z) << int(t.kind()) << " " << i;
    }
  }
  // A parameter batches its constant too.
  std::vector<Vec3> out(points.size());
  TextureParam(Vec3(0.1f, 0.2f, 0.3f)).EvalBatch(points, out);
  EXPECT_EQ(out.back(), Vec3(0.1f, 0.2f, 0.3f));
}

TEST(MitsubaTexture, MeshAttributesInterpolateVerticesAndTakeFaces) {
  auto data = std::make_shared<MeshAttributeData>();
  data->corners = {0, 1, 2, 2, 1, 3};  // two triangles
  data->attributes.push_back({"vertex_color", 3, false, {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1}});
  data->attributes.push_back({"face_weight", 1, true, {0.25f, 0.75f}});
  const MeshAttributeTexture color(data, 0, 1.0f), weight(data, 1, 2.0f);
  // (1 - b1 - b2) a0 + b1 a1 + b2 a2 on triangle 1 = (2, 1, 3).
  const Vec3 c = color.Eval(TexturePoint(Vec2(), 1, Vec2(0.25f, 0.5f)));
  EXPECT_FLOAT_EQ(c.x, 0.5f);
  EXPECT_FLOAT_EQ(c.y, 0.75f);
  EXPECT_FLOAT_EQ(c.z, 0.75f);
  EXPECT_FLOAT_EQ(color.EvalFloat(TexturePoint(Vec2(), 0, Vec2(0, 0))), 0.212671f);
  EXPECT_EQ(weight.Eval(TexturePoint(Vec2(), 1, Vec2(0.3f, 0.3f))), Vec3(1.5f));
  EXPECT_EQ(weight.EvalFloat(TexturePoint(Vec2(), 0, Vec2(0.3f, 0.3f))), 0.5f);
  EXPECT_EQ(weight.Eval(TexturePoint(Vec2(), 2, Vec2())), Vec3(0.0f));  // no such triangle
  EXPECT_EQ(weight.Average(), Vec3(1.0f));
}

}  // namespace
}  // namespace lanes
