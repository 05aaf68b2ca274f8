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

Texture::Texture(RgbImage image, Vec2 uv_scale) : image_(std::move(image)), uv_scale_(uv_scale) {
  LANES_CHECK(image_.width > 0 && image_.height > 0);
  LANES_CHECK(image_.rgb.size() == 3 * size_t(image_.width) * size_t(image_.height));
  double sum[3] = {0, 0, 0};
  for (size_t i = 0; i < image_.rgb.size(); i += 3)
    for (int c = 0; c < 3; ++c) sum[c] += image_.rgb[i + c];
  const double n = double(image_.width) * double(image_.height);
  average_ = Vec3(float(sum[0] / n), float(sum[1] / n), float(sum[2] / n));
}

Vec3 Texture::Eval(const TexturePoint& at) const {
  const Vec2 uv = at.uv;
  const int w = image_.width, h = image_.height;
  // Texel centres sit at half-integer positions; rows are stored top first while v = 0 is the
  // bottom edge, hence the flip.
  const float x = uv.x * uv_scale_.x * float(w) - 0.5f;
  const float y = (1.0f - uv.y * uv_scale_.y) * float(h) - 0.5f;
  if (!std::isfinite(x) || !std::isfinite(y)) return average_;
  const float fx = std::floor(x), fy = std::floor(y);
  const float tx = x - fx, ty = y - fy;
  // Reduce before converting so that huge coordinates do not overflow int.
  const int x0 = Wrap(int(std::fmod(fx, float(w))), w), y0 = Wrap(int(std::fmod(fy, float(h))), h);
  const int x1 = x0 + 1 == w ? 0 : x0 + 1, y1 = y0 + 1 == h ? 0 : y0 + 1;
  auto texel = [&](int px, int py) {
    const float* p = &image_.rgb[3 * (size_t(py) * size_t(w) + size_t(px))];
    return Vec3(p[0], p[1], p[2]);
  };
  return (texel(x0, y0) * (1 - tx) + texel(x1, y0) * tx) * (1 - ty) +
         (texel(x0, y1) * (1 - tx) + texel(x1, y1) * tx) * ty;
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
