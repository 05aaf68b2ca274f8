#pragma once
// Image textures for BSDF parameters (lanes' extension to Nori: <texture type="bitmap">).

#include <memory>
#include <string>

#include "core/vec.h"
#include "io/image_io.h"
#include "render/materials/texture_point.h"

namespace lanes {

struct SceneNode;

/// A bitmap looked up by texture coordinates with bilinear filtering and repeat wrapping.
/// Values are linear RGB: EXR as stored, PNG decoded from sRGB.
class Texture {
 public:
  explicit Texture(RgbImage image, Vec2 uv_scale = Vec2(1, 1));
  /// The filtered value at uv (v = 0 is the image's bottom row, as in OBJ files).
  Vec3 Eval(const TexturePoint& at) const;
  /// The mean over the whole image (what a mesh without texture coordinates sees).
  Vec3 Average() const { return average_; }
  int width() const { return image_.width; }
  int height() const { return image_.height; }

 private:
  RgbImage image_;
  Vec2 uv_scale_;
  Vec3 average_;
};

/// Reads a <texture type="bitmap"> node: `filename` (EXR or PNG, relative to the scene file),
/// optional `uscale`, `vscale` (default 1). Throws Error naming the node's location.
std::shared_ptr<const Texture> LoadTexture(const SceneNode& node);

}  // namespace lanes
