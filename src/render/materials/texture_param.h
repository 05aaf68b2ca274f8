#pragma once
// A material or emitter parameter that is either a constant or a texture, as Mitsuba's
// texture-valued parameters are (a reflectance, a roughness, a blend weight).

#include <memory>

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
  /// texture's luminance (Rec. 709 weights), as Mitsuba evaluates an RGB texture as a float.
  float EvalFloat(const TexturePoint& at) const {
    if (!texture) return value.x;
    const Vec3 c = texture->Eval(at);
    return 0.212671f * c.x + 0.715160f * c.y + 0.072169f * c.z;
  }
  /// The mean over the texture (the constant itself), for albedo estimates and lobe weights
  /// that must not depend on the point.
  Vec3 Mean() const { return texture ? texture->Average() : value; }
};

}  // namespace lanes
