#pragma once
// Where on a surface a texture is looked up. Bitmaps and procedural textures read uv; a mesh
// attribute reads the triangle (its index within its own mesh) and the hit's barycentrics.

#include <cstdint>

#include "core/frame.h"
#include "core/vec.h"

namespace lanes {

/// The differential geometry of a surface point, world space, for the BSDFs that perturb the
/// shading frame (normalmap, bumpmap): Mitsuba's si.dp_du, si.dp_dv, si.n and si.sh_frame.
struct SurfaceDifferentials {
  Vec3 dp_du{1, 0, 0}, dp_dv{0, 1, 0};  ///< position derivatives along the texture's u and v
  Vec3 ng{0, 0, 1};                     ///< unit geometric normal
  Frame frame;                          ///< the shading frame the BSDF's local directions live in
};

struct TexturePoint {
  Vec2 uv{0.0f, 0.0f};    ///< interpolated texture coordinates (0 when the surface has none)
  uint32_t triangle = 0;  ///< triangle index within its mesh (0 for analytic shapes)
  Vec2 bary{0.0f, 0.0f};  ///< barycentrics (b1, b2) of the hit: p = (1-b1-b2) p0 + b1 p1 + b2 p2
  /// Set where the BSDF NeedsTangentFrame (integrators' ShadingFrame); null elsewhere, which the
  /// frame-perturbing BSDFs read as the world frame itself (s = dp/du = x, n = ng = z).
  const SurfaceDifferentials* surface = nullptr;

  TexturePoint() = default;
  /// A point known only by its texture coordinates (tests, lights, the BSDF χ² tests).
  TexturePoint(Vec2 at_uv) : uv(at_uv) {}  // NOLINT: implicit, so a uv reads as a point
  TexturePoint(Vec2 at_uv, uint32_t tri, Vec2 b) : uv(at_uv), triangle(tri), bary(b) {}
};

}  // namespace lanes
