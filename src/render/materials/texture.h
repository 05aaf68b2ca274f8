#pragma once
// Textures: what a texture-valued parameter looks up at a surface point. One tagged value
// (Texture::Kind) over a small family: a constant, lanes' Nori-dialect bitmap, and Mitsuba 3's
// bitmap, checkerboard and mesh_attribute (each in its own file). Lookups switch on the kind,
// no virtual call; EvalBatch switches once for a whole span of points.
//
// Texture coordinates: lanes stores v with Nori's convention, v = 0 at an image's bottom row,
// so the Mitsuba assembler flips its meshes' v (render/assembly/mitsuba_shapes.cc) and its
// shapes' (Scene::Surface). Mitsuba's textures are defined on Mitsuba's uv, (u, 1 - v) of
// lanes' (MitsubaUv), where v = 0 is the top row.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <variant>

#include "core/vec.h"
#include "io/image_io.h"
#include "render/materials/bitmap_texture.h"
#include "render/materials/checkerboard_texture.h"
#include "render/materials/mesh_attribute_texture.h"
#include "render/materials/texture_point.h"

namespace lanes {

struct SceneNode;

/// Mitsuba's texture coordinates of a lanes surface point: (u, 1 - v).
inline Vec2 MitsubaUv(const TexturePoint& at) { return Vec2(at.uv.x, 1.0f - at.uv.y); }

/// lanes' Nori-dialect bitmap: bilinear with repeat wrapping at uv * (uscale, vscale), v = 0
/// the image's bottom row. Values are linear RGB: EXR as stored, PNG decoded from sRGB.
struct NoriBitmap {
  RgbImage image;
  Vec2 uv_scale{1.0f, 1.0f};
  Vec3 average{0.0f};

  Vec3 Eval(Vec2 uv) const;
};

class Texture {
 public:
  enum class Kind : uint8_t { kConstant, kNoriBitmap, kBitmap, kCheckerboard, kMeshAttribute };

  /// lanes' Nori-dialect bitmap (NoriBitmap).
  explicit Texture(RgbImage image, Vec2 uv_scale = Vec2(1, 1));
  /// The same colour everywhere (a checkerboard's constant colour).
  explicit Texture(Vec3 constant) : value_(constant) {}
  explicit Texture(BitmapTexture bitmap) : value_(std::move(bitmap)) {}
  explicit Texture(CheckerboardTexture checkerboard) : value_(std::move(checkerboard)) {}
  explicit Texture(MeshAttributeTexture attribute) : value_(std::move(attribute)) {}

  Kind kind() const { return Kind(value_.index()); }
  /// The colour at a surface point.
  Vec3 Eval(const TexturePoint& at) const;
  /// The value a scalar parameter (a roughness, a weight) reads: a grey bitmap's or a
  /// 1-channel attribute's value, else the luminance (Rec. 709) of the colour, except for the
  /// checkerboard, which follows Mitsuba's eval_1 (CheckerboardTexture::EvalFloat).
  float EvalFloat(const TexturePoint& at) const;
  /// Eval at each of `at` into the same place of `out` (at least as long), equal to looking
  /// them up one at a time; the kind is dispatched once per call.
  void EvalBatch(std::span<const TexturePoint> at, std::span<Vec3> out) const;
  /// The mean over the texture (what a mesh without texture coordinates sees, and what albedo
  /// estimates use).
  Vec3 Average() const;
  /// A bitmap's size in texels (0 for other kinds).
  int width() const;
  int height() const;

  /// The kind's alternative (for tests and tools that look inside), or nullptr.
  template <typename T>
  const T* As() const { return std::get_if<T>(&value_); }

 private:
  // In Kind's order.
  std::variant<Vec3, NoriBitmap, BitmapTexture, CheckerboardTexture, MeshAttributeTexture> value_;
};

/// Reads a Nori-dialect <texture type="bitmap"> node: `filename` (EXR or PNG, relative to the
/// scene file), optional `uscale`, `vscale` (default 1). Throws Error naming the node's location.
std::shared_ptr<const Texture> LoadTexture(const SceneNode& node);

}  // namespace lanes
