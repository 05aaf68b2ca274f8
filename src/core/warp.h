#pragma once
// Warps from the unit square to directions, with their densities (per unit solid angle).

#include <algorithm>
#include <cmath>

#include "core/vec.h"

namespace lanes {

/// Uniform direction on the +z hemisphere.
inline Vec3 SquareToUniformHemisphere(Vec2 u) {
  float z = u.x;
  float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  float phi = 2.0f * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}
inline float UniformHemispherePdf(Vec3 v) { return v.z >= 0 ? 0.5f * kInvPi : 0.0f; }

/// Uniform point on the unit disk (polar map).
inline Vec2 SquareToUniformDisk(Vec2 u) {
  float r = std::sqrt(u.x);
  float phi = 2.0f * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi)};
}

/// Cosine-weighted direction on the +z hemisphere (Malley's method).
inline Vec3 SquareToCosineHemisphere(Vec2 u) {
  Vec2 d = SquareToUniformDisk(u);
  float z = std::sqrt(std::max(0.0f, 1.0f - d.x * d.x - d.y * d.y));
  return {d.x, d.y, z};
}
inline float CosineHemispherePdf(Vec3 v) { return v.z >= 0 ? v.z * kInvPi : 0.0f; }

}  // namespace lanes
