#include "render/materials/checkerboard_texture.h"

#include <cmath>

#include "render/materials/texture.h"

namespace lanes {

bool CheckerboardShowsColor0(Vec2 uv) {
  const bool upper_u = uv.x - std::floor(uv.x) > 0.5f, upper_v = uv.y - std::floor(uv.y) > 0.5f;
  return upper_u == upper_v;
}

Vec3 CheckerboardTexture::Eval(Vec2 uv, const TexturePoint& at) const {
  return (CheckerboardShowsColor0(to_uv.Apply(uv)) ? color0 : color1)->Eval(at);
}

float CheckerboardTexture::EvalFloat(Vec2 uv, const TexturePoint& at) const {
  return (CheckerboardShowsColor0(to_uv.Apply(uv)) ? color1 : color0)->EvalFloat(at);
}

Vec3 CheckerboardTexture::Average() const { return (color0->Average() + color1->Average()) * 0.5f; }

}  // namespace lanes
