#pragma once
// A material or emitter parameter that is either a constant or a texture, as Mitsuba's
// texture-valued parameters are (a reflectance, a roughness, a blend weight).

#include <memory>
#include <span>

#include "core/vec.h"
#include "render/materials/texture.h"
#include "render/materials/texture_point.h"

namespace lanes {

struct TextureParam {
  Vec3 value{0.0f};                        ///< used when texture is unset
  std::shared_ptr<const Texture> texture;  ///< overrides value when set

  TextureParam() = default;
  TextureParam(Vec3 constant) : value(constant) {}  // NOLINT: a constant reads as a parameter
  TextureParam(float constant) : value(constant) {}  // NOLINT

  bool IsConstant() const { return !texture; }
  /// The colour at a surface point.
  Vec3 Eval(const TexturePoint& at) const { return texture ? texture->Eval(at) : value; }
  /// A scalar parameter's value: a constant's first component (scalars are stored grey), a
  /// texture's scalar lookup (Texture::EvalFloat: a grey texture's value, an RGB one's
  /// luminance, as Mitsuba's eval_1).
  float EvalFloat(const TexturePoint& at) const { return texture ? texture->EvalFloat(at) : value.x; }
  /// Eval at each of `at` into `out` (at least as long), as Texture::EvalBatch.
  void EvalBatch(std::span<const TexturePoint> at, std::span<Vec3> out) const {
    if (texture) {
      texture->EvalBatch(at, out);
      return;
    }
    for (size_t i = 0; i < at.size(); ++i) out[i] = value;
  }
  /// The mean over the texture (the constant itself), for albedo estimates and lobe weights
  /// that must not depend on the point.
  Vec3 Mean() const { return texture ? texture->Average() : value; }
};

}  // namespace lanes
