#pragma once
// Mitsuba 3's checkerboard texture (src/textures/checkerboard.cpp): two colours, each itself a
// texture, in a pattern of unit-square cells halved in u and v, after an optional to_uv.

#include <memory>

#include "core/vec.h"
#include "render/materials/texture_point.h"
#include "render/materials/uv_transform.h"

namespace lanes {

class Texture;

/// Whether Mitsuba's checkerboard shows color0 at its uv (after to_uv): where the
/// fractional parts of u and v are both above 1/2 or both at most 1/2. (Mitsuba's scalar
/// lookup, eval_1, swaps the two colours; CheckerboardTexture::EvalFloat follows it.)
bool CheckerboardShowsColor0(Vec2 uv);

struct CheckerboardTexture {
  std::shared_ptr<const Texture> color0, color1;  ///< Mitsuba's defaults are 0.4 and 0.2
  UvTransform to_uv;

  /// color0 or color1, looked up at `at`, by the cell of Mitsuba's uv `uv`.
  Vec3 Eval(Vec2 uv, const TexturePoint& at) const;
  /// Mitsuba's eval_1: the other colour's scalar value, per that plugin's legacy convention.
  float EvalFloat(Vec2 uv, const TexturePoint& at) const;
  /// Half of each colour's mean (Mitsuba's mean()).
  Vec3 Average() const;
};

}  // namespace lanes
