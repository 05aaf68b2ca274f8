#include "render/materials/texture.h"

#include <cctype>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/log.h"
#include "scene/scene_node.h"

namespace lanes {
namespace {

/// i mod n in [0, n) for any sign of i: repeat wrapping.
int Wrap(int i, int n) {
  const int r = i % n;
  return r < 0 ? r + n : r;
}

bool HasExtension(const std::filesystem::path& p, const char* lower) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == lower;
}

}  // namespace

Vec3 NoriBitmap::Eval(Vec2 uv) const {
  const int w = image.width, h = image.height;
  // Texel centres sit at half-integer positions; rows are stored top first while v = 0 is the
  // bottom edge, hence the flip.
  const float x = uv.x * uv_scale.x * float(w) - 0.5f;
  const float y = (1.0f - uv.y * uv_scale.y) * float(h) - 0.5f;
  if (!std::isfinite(x) || !std::isfinite(y)) return average;
  const float fx = std::floor(x), fy = std::floor(y);
  const float tx = x - fx, ty = y - fy;
  // Reduce before converting so that huge coordinates do not overflow int.
  const int x0 = Wrap(int(std::fmod(fx, float(w))), w), y0 = Wrap(int(std::fmod(fy, float(h))), h);
  const int x1 = x0 + 1 == w ? 0 : x0 + 1, y1 = y0 + 1 == h ? 0 : y0 + 1;
  auto texel = [&](int px, int py) {
    const float* p = &image.rgb[3 * (size_t(py) * size_t(w) + size_t(px))];
    return Vec3(p[0], p[1], p[2]);
  };
  return (texel(x0, y0) * (1 - tx) + texel(x1, y0) * tx) * (1 - ty) +
         (texel(x0, y1) * (1 - tx) + texel(x1, y1) * tx) * ty;
}

Texture::Texture(RgbImage image, Vec2 uv_scale) {
  LANES_CHECK(image.width > 0 && image.height > 0);
  LANES_CHECK(image.rgb.size() == 3 * size_t(image.width) * size_t(image.height));
  NoriBitmap b;
  double sum[3] = {0, 0, 0};
  for (size_t i = 0; i < image.rgb.size(); i += 3)
    for (int c = 0; c < 3; ++c) sum[c] += image.rgb[i + c];
  const double n = double(image.width) * double(image.height);
  b.average = Vec3(float(sum[0] / n), float(sum[1] / n), float(sum[2] / n));
  b.image = std::move(image);
  b.uv_scale = uv_scale;
  value_ = std::move(b);
}

Vec3 Texture::Eval(const TexturePoint& at) const {
  switch (kind()) {
    case Kind::kConstant: return *std::get_if<Vec3>(&value_);
    case Kind::kNoriBitmap: return std::get_if<NoriBitmap>(&value_)->Eval(at.uv);
    case Kind::kBitmap: return std::get_if<BitmapTexture>(&value_)->Eval(MitsubaUv(at));
    case Kind::kCheckerboard: return std::get_if<CheckerboardTexture>(&value_)->Eval(MitsubaUv(at), at);
    case Kind::kMeshAttribute: return std::get_if<MeshAttributeTexture>(&value_)->Eval(at);
  }
  return Vec3(0.0f);
}

float Texture::EvalFloat(const TexturePoint& at) const {
  switch (kind()) {
    case Kind::kBitmap: return std::get_if<BitmapTexture>(&value_)->EvalFloat(MitsubaUv(at));
    case Kind::kCheckerboard: return std::get_if<CheckerboardTexture>(&value_)->EvalFloat(MitsubaUv(at), at);
    case Kind::kMeshAttribute: return std::get_if<MeshAttributeTexture>(&value_)->EvalFloat(at);
    default: return Luminance(Eval(at));
  }
}

void Texture::EvalBatch(std::span<const TexturePoint> at, std::span<Vec3> out) const {
  LANES_CHECK(out.size() >= at.size());
  const size_t n = at.size();
  switch (kind()) {
    case Kind::kConstant: {
      const Vec3 c = *std::get_if<Vec3>(&value_);
      for (size_t i = 0; i < n; ++i) out[i] = c;
      return;
    }
    case Kind::kNoriBitmap: {
      const NoriBitmap& b = *std::get_if<NoriBitmap>(&value_);
      for (size_t i = 0; i < n; ++i) out[i] = b.Eval(at[i].uv);
      return;
    }
    case Kind::kBitmap: {
      const BitmapTexture& b = *std::get_if<BitmapTexture>(&value_);
      for (size_t i = 0; i < n; ++i) out[i] = b.Eval(MitsubaUv(at[i]));
      return;
    }
    case Kind::kCheckerboard: {
      const CheckerboardTexture& c = *std::get_if<CheckerboardTexture>(&value_);
      for (size_t i = 0; i < n; ++i) out[i] = c.Eval(MitsubaUv(at[i]), at[i]);
      return;
    }
    case Kind::kMeshAttribute: {
      const MeshAttributeTexture& a = *std::get_if<MeshAttributeTexture>(&value_);
      for (size_t i = 0; i < n; ++i) out[i] = a.Eval(at[i]);
      return;
    }
  }
}

Vec3 Texture::Average() const {
  switch (kind()) {
    case Kind::kConstant: return *std::get_if<Vec3>(&value_);
    case Kind::kNoriBitmap: return std::get_if<NoriBitmap>(&value_)->average;
    case Kind::kBitmap: return std::get_if<BitmapTexture>(&value_)->Average();
    case Kind::kCheckerboard: return std::get_if<CheckerboardTexture>(&value_)->Average();
    case Kind::kMeshAttribute: return std::get_if<MeshAttributeTexture>(&value_)->Average();
  }
  return Vec3(0.0f);
}

int Texture::width() const {
  if (const auto* b = As<NoriBitmap>()) return b->image.width;
  if (const auto* b = As<BitmapTexture>()) return b->width();
  return 0;
}

int Texture::height() const {
  if (const auto* b = As<NoriBitmap>()) return b->image.height;
  if (const auto* b = As<BitmapTexture>()) return b->height();
  return 0;
}

std::shared_ptr<const Texture> LoadTexture(const SceneNode& node) {
  if (node.type != "bitmap")
    throw Error(node.location, "unknown texture type '" + node.type + "' (expected bitmap)");
  if (!node.children.empty())
    throw Error(node.children[0]->location, "<texture> cannot contain <" + node.children[0]->tag + ">");
  const PropertyList& p = node.properties;
  std::filesystem::path file = p.GetString("filename");
  const SourceLocation& where = p.LocationOf("filename");
  if (file.is_relative()) file = std::filesystem::path(node.base_directory) / file;
  file = file.lexically_normal();
  Vec2 scale(p.GetFloat("uscale", 1.0f), p.GetFloat("vscale", 1.0f));
  for (const char* name : {"uscale", "vscale"}) {
    const float v = name[0] == 'u' ? scale.x : scale.y;
    if (!std::isfinite(v) || v == 0)
      throw Error(p.LocationOf(name), std::string("texture '") + name + "' must be a finite non-zero number");
  }

  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw Error(where, "cannot read texture '" + file.string() + "': no such file");
  RgbImage image;
  try {
    if (HasExtension(file, ".exr")) {
      image = ReadExr(file.string());
    } else if (HasExtension(file, ".png")) {
      image = ReadPng(file.string());
    } else {
      throw Error("unsupported image format '" + file.extension().string() + "' (expected .exr or .png)");
    }
  } catch (const Error& e) {
    // The image reader names the image; the scene line is where the user has to look.
    throw Error(where, "cannot read texture '" + file.string() + "': " + e.what());
  }
  if (image.width <= 0 || image.height <= 0)
    throw Error(where, "texture '" + file.string() + "' has no pixels");
  for (const std::string& name : p.UnreadNames())
    Warn(p.LocationOf(name).ToString() + ": property '" + name + "' is not used by <texture type=\"bitmap\">");
  return std::make_shared<const Texture>(std::move(image), scale);
}

}  // namespace lanes
