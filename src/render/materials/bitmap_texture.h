#pragma once
// Mitsuba 3's bitmap texture (src/textures/bitmap.cpp and Dr.Jit's Texture): texels at pixel
// centres, v = 0 at the image's top row, nearest or bilinear filtering, repeat, mirror or clamp
// wrapping, an optional to_uv transform, and Mitsuba's decoding of the file's values.

#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/vec.h"
#include "render/materials/uv_transform.h"

namespace lanes {

enum class FilterType : uint8_t {
  kBilinear,  ///< the four nearest texel centres, weighted by distance
  kNearest,   ///< the texel the point falls in
};

enum class WrapMode : uint8_t {
  kRepeat,  ///< tile the image
  kMirror,  ///< tile it flipped every other time
  kClamp,   ///< extend the edge texels
};

/// How texels are stored (Mitsuba's `format`).
enum class TexelFormat : uint8_t {
  kAuto,     ///< half precision for files of 16 bits or fewer per channel, else single
  kVariant,  ///< single precision
  kFp16,     ///< half precision
};

/// Linear texel values, row-major, top row first: 1 channel (grey) or 3 (RGB).
struct BitmapImage {
  int width = 0, height = 0;
  int channels = 3;
  std::vector<float> texels;
};

/// The texel index of integer texel position i along an axis of n texels, as Dr.Jit wraps it:
/// clamp to [0, n); repeat i mod n; mirror reflects every other tile (..., 1, 0 | 0, 1, ...,
/// n-1 | n-1, ...).
int64_t WrapTexel(int64_t i, int64_t n, WrapMode mode);

/// f rounded to the nearest half-precision value (ties to even; beyond 65504 an infinity), as
/// Mitsuba stores an fp16 texel.
float RoundToHalf(float f);

class BitmapTexture {
 public:
  /// image must have 1 or 3 channels and at least 2x2 texels (LoadBitmapImage sees to both).
  BitmapTexture(BitmapImage image, FilterType filter, WrapMode wrap, UvTransform to_uv);

  /// The value at Mitsuba's uv (v = 0 at the top row) after to_uv: nearest takes the texel
  /// (floor(u w), floor(v h)); bilinear blends the four around (u w - 1/2, v h - 1/2). Both
  /// wrap each texel index alone. A grey image gives grey. Non-finite uv gives Average().
  Vec3 Eval(Vec2 uv) const;
  /// A scalar lookup: the value of a grey image, the luminance (Rec. 709) of an RGB one.
  float EvalFloat(Vec2 uv) const;
  /// The mean texel.
  Vec3 Average() const { return average_; }
  int width() const { return image_.width; }
  int height() const { return image_.height; }
  int channels() const { return image_.channels; }

 private:
  Vec3 Texel(int64_t x, int64_t y) const;
  Vec3 Lookup(Vec2 uv) const;

  BitmapImage image_;
  FilterType filter_;
  WrapMode wrap_;
  UvTransform to_uv_;
  Vec3 average_;
};

/// Reads a bitmap texture's file as Mitsuba 3 does in RGB mode: EXR values as stored (R, G, B,
/// or Y alone as grey); PNG grey (with or without alpha) as one channel and RGB(A) as three,
/// alpha dropped, 8- or 16-bit samples divided by 255 or 65535 and, unless raw, decoded from
/// sRGB; texels rounded to half precision as `format` says; an image narrower or shorter than
/// 2 texels repeated to 2 (Mitsuba's resampling gives the same). Throws Error at `where` for a
/// missing or unreadable file, an extension other than .exr or .png, or an EXR without colour.
BitmapImage LoadBitmapImage(const std::string& path, bool raw, TexelFormat format, const SourceLocation& where);

}  // namespace lanes
