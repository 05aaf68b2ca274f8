#include "render/materials/bitmap_texture.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/input_recorder.h"
#include "core/log.h"
#include "core/srgb.h"
#include "io/image_io.h"
#include "io/png_samples.h"

namespace lanes {
namespace {

/// The integer of a floor()ed texel coordinate. Floats from 2^30 up are whole numbers far
/// outside the image: clamping needs only their side, repeat and mirror only their place in a
/// 2n period, which fmod finds exactly.
int64_t TexelIndex(float floored, int n, WrapMode mode) {
  if (std::fabs(floored) >= 1073741824.0f)
    floored = mode == WrapMode::kClamp ? std::clamp(floored, -1.0f, float(n)) : std::fmod(floored, 2.0f * float(n));
  return int64_t(floored);
}

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

/// R, G, B (3 channels) or, failing those, Y (1 channel) of an EXR.
BitmapImage ExrTexels(const std::string& path) {
  ExrImage exr = ReadExrImage(path);
  InputRecorder::RecordFile(path);  // for the scene's input hash, when one is taken
  BitmapImage image;
  image.width = exr.image.width;
  image.height = exr.image.height;
  const auto has = [&](const char* name) {
    return std::find(exr.channels.begin(), exr.channels.end(), name) != exr.channels.end();
  };
  if (has("R") || has("G") || has("B")) {
    image.channels = 3;
    image.texels = std::move(exr.image.rgb);
    return image;
  }
  for (const ImageLayer& layer : exr.layers) {
    if (!layer.name.empty()) continue;
    const auto y = std::find(layer.channels.begin(), layer.channels.end(), "Y");
    if (y == layer.channels.end()) continue;
    const size_t stride = layer.channels.size(), c = size_t(y - layer.channels.begin());
    image.channels = 1;
    for (size_t i = c; i < layer.values.size(); i += stride) image.texels.push_back(layer.values[i]);
    return image;
  }
  throw Error(SourceLocation{path}, "the EXR has no R, G, B or Y channel");
}

/// Grey (and grey + alpha) as one channel, RGB(A) as three, alpha dropped (Mitsuba's bitmap
/// converts Y[A] to Y and RGB[A] to RGB without premultiplying).
BitmapImage PngTexels(const std::string& path, bool raw) {
  const PngSamples png = ReadPngSamples(path);
  BitmapImage image;
  image.width = png.width;
  image.height = png.height;
  image.channels = png.channels <= 2 ? 1 : 3;
  // Mitsuba converts an integer sample to float and multiplies it by 1 / (2^bits - 1).
  const float scale = float(1.0 / (png.bit_depth == 8 ? 255.0 : 65535.0));
  const size_t pixels = size_t(png.width) * size_t(png.height);
  image.texels.reserve(pixels * size_t(image.channels));
  for (size_t p = 0; p < pixels; ++p)
    for (int c = 0; c < image.channels; ++c) {
      const float v = float(png.samples[p * size_t(png.channels) + size_t(c)]) * scale;
      image.texels.push_back(raw ? v : SrgbToLinear(v));
    }
  return image;
}

/// Repeats the single column or row of a 1-texel-wide or -high image (Mitsuba resamples such
/// images to 2 texels with a tent filter, which over one texel gives that texel).
void WidenToTwo(BitmapImage* image) {
  const int w = std::max(image->width, 2), h = std::max(image->height, 2), c = image->channels;
  std::vector<float> texels(size_t(w) * size_t(h) * size_t(c));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < c; ++k)
        texels[(size_t(y) * size_t(w) + size_t(x)) * size_t(c) + size_t(k)] =
            image->texels[(size_t(std::min(y, image->height - 1)) * size_t(image->width) +
                           size_t(std::min(x, image->width - 1))) * size_t(c) + size_t(k)];
  image->width = w;
  image->height = h;
  image->texels = std::move(texels);
}

}  // namespace

int64_t WrapTexel(int64_t i, int64_t n, WrapMode mode) {
  if (mode == WrapMode::kClamp) return std::clamp<int64_t>(i, 0, n - 1);
  int64_t tile = i / n, m = i % n;  // floor division: tile of i, m its place in [0, n)
  if (m < 0) {
    m += n;
    --tile;
  }
  if (mode == WrapMode::kMirror && (tile & 1) != 0) return n - 1 - m;
  return m;
}

float RoundToHalf(float f) {
  if (!std::isfinite(f) || f == 0) return f;
  const float a = std::fabs(f);
  if (a >= 65520.0f) return std::copysign(std::numeric_limits<float>::infinity(), f);  // past 65504's half-way
  // Half has 11 significant bits, and a fixed quantum of 2^-24 below its normal range.
  int exponent;
  std::frexp(a, &exponent);
  const float quantum = a < 6.103515625e-05f ? 5.9604644775390625e-08f : std::ldexp(1.0f, exponent - 11);
  return std::copysign(std::nearbyint(a / quantum) * quantum, f);
}

BitmapTexture::BitmapTexture(BitmapImage image, FilterType filter, WrapMode wrap, UvTransform to_uv)
    : image_(std::move(image)), filter_(filter), wrap_(wrap), to_uv_(to_uv) {
  LANES_CHECK(image_.width >= 2 && image_.height >= 2);
  LANES_CHECK(image_.channels == 1 || image_.channels == 3);
  LANES_CHECK(image_.texels.size() == size_t(image_.channels) * size_t(image_.width) * size_t(image_.height));
  double sum[3] = {0, 0, 0};
  const size_t c = size_t(image_.channels);
  for (size_t i = 0; i < image_.texels.size(); i += c)
    for (size_t k = 0; k < 3; ++k) sum[k] += image_.texels[i + std::min(k, c - 1)];
  const double n = double(image_.width) * double(image_.height);
  average_ = Vec3(float(sum[0] / n), float(sum[1] / n), float(sum[2] / n));
}

Vec3 BitmapTexture::Texel(int64_t x, int64_t y) const {
  const size_t i = (size_t(WrapTexel(y, image_.height, wrap_)) * size_t(image_.width) +
                    size_t(WrapTexel(x, image_.width, wrap_))) * size_t(image_.channels);
  const float* t = &image_.texels[i];
  return image_.channels == 1 ? Vec3(t[0]) : Vec3(t[0], t[1], t[2]);
}

Vec3 BitmapTexture::Lookup(Vec2 uv) const {
  const Vec2 p = to_uv_.Apply(uv);
  const int w = image_.width, h = image_.height;
  if (filter_ == FilterType::kNearest) {
    const float x = p.x * float(w), y = p.y * float(h);
    if (!std::isfinite(x) || !std::isfinite(y)) return average_;
    return Texel(TexelIndex(std::floor(x), w, wrap_), TexelIndex(std::floor(y), h, wrap_));
  }
  const float x = p.x * float(w) - 0.5f, y = p.y * float(h) - 0.5f;
  if (!std::isfinite(x) || !std::isfinite(y)) return average_;
  const float fx = std::floor(x), fy = std::floor(y);
  const float w1x = x - fx, w1y = y - fy, w0x = 1.0f - w1x, w0y = 1.0f - w1y;
  const int64_t x0 = TexelIndex(fx, w, wrap_), y0 = TexelIndex(fy, h, wrap_);
  // Dr.Jit's accumulation order: (0,0), (1,0), (0,1), (1,1).
  Vec3 out = Texel(x0, y0) * (w0x * w0y);
  out = out + Texel(x0 + 1, y0) * (w1x * w0y);
  out = out + Texel(x0, y0 + 1) * (w0x * w1y);
  return out + Texel(x0 + 1, y0 + 1) * (w1x * w1y);
}

Vec3 BitmapTexture::Eval(Vec2 uv) const { return Lookup(uv); }

float BitmapTexture::EvalFloat(Vec2 uv) const {
  const Vec3 c = Lookup(uv);
  return image_.channels == 1 ? c.x : Luminance(c);
}

BitmapImage LoadBitmapImage(const std::string& path, bool raw, TexelFormat format, const SourceLocation& where) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(where, "cannot read texture '" + path + "': no such file");
  const std::string ext = LowerExtension(path);
  BitmapImage image;
  try {
    if (ext == ".exr") image = ExrTexels(path);
    else if (ext == ".png") image = PngTexels(path, raw);
    else throw Error("unsupported image format '" + ext + "' (lanes reads .exr and .png)");
  } catch (const Error& e) {
    // The image reader names the image; the scene line is where the user has to look.
    throw Error(where, "cannot read texture '" + path + "': " + e.what());
  }
  if (image.width <= 0 || image.height <= 0) throw Error(where, "texture '" + path + "' has no pixels");
  // PNG samples have 8 or 16 bits, which Mitsuba's "auto" stores in half precision; EXR
  // values are already as precise as their file (half or single).
  if (format == TexelFormat::kFp16 || (format == TexelFormat::kAuto && ext == ".png"))
    for (float& t : image.texels) t = RoundToHalf(t);
  if (image.width < 2 || image.height < 2) {
    Warn(where.ToString() + ": texture '" + path + "' is smaller than 2x2 texels; its edge texels are repeated "
         "to make it 2 wide and high, as Mitsuba resamples it");
    WidenToTwo(&image);
  }
  return image;
}

}  // namespace lanes
