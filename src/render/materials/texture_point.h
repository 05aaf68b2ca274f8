#pragma once
// Where on a surface a texture is looked up. Bitmaps and procedural textures read uv; a mesh
// attribute reads the triangle (its index within its own mesh) and the hit's barycentrics.

#include <cstdint>

#include "core/vec.h"

namespace lanes {

struct TexturePoint {
  Vec2 uv{0.0f, 0.0f};    ///< interpolated texture coordinates (0 when the surface has none)
  uint32_t triangle = 0;  ///< triangle index within its mesh (0 for analytic shapes)
  Vec2 bary{0.0f, 0.0f};  ///< barycentrics (b1, b2) of the hit: p = (1-b1-b2) p0 + b1 p1 + b2 p2

  TexturePoint() = default;
  /// A point known only by its texture coordinates (tests, lights, the BSDF χ² tests).
  TexturePoint(Vec2 at_uv) : uv(at_uv) {}  // NOLINT: implicit, so a uv reads as a point
  TexturePoint(Vec2 at_uv, uint32_t tri, Vec2 b) : uv(at_uv), triangle(tri), bary(b) {}
};

}  // namespace lanes
