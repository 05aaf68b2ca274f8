#pragma once
// The latitude-longitude parameterisation lanes' envmap uses, in the light's local frame.
// It is Mitsuba's (so maps made for Mitsuba appear the same way round): +y is up, θ is the
// angle from +y, φ = atan2(x, −z) in [0, 2π), and a point (u, v) of the unit square, with
// u = φ / 2π along a row and v = θ / π down the image (row 0 is the top, looking up), maps to
//   direction = (sin φ sin θ, cos θ, −cos φ sin θ).
// So the centre of the image (u = v = ½) looks along +z, u = 0 along −z, u = ¼ along +x.
// Area element: dω = sin θ dθ dφ = 2π² sin θ du dv.

#include <cmath>

#include "core/vec.h"

namespace lanes {

/// The unit direction of lat-long coordinates (u, v) ∈ [0, 1]².
inline Vec3 LatLongToDirection(Vec2 uv) {
  const float phi = 2.0f * kPi * uv.x, theta = kPi * uv.y;
  const float sin_theta = std::sin(theta);
  return {std::sin(phi) * sin_theta, std::cos(theta), -std::cos(phi) * sin_theta};
}

/// The lat-long coordinates in [0, 1)×[0, 1] of a unit direction (the inverse of the above).
inline Vec2 DirectionToLatLong(Vec3 d) {
  // atan2 rather than acos(y): acos loses half its digits near the poles.
  const float theta = std::atan2(std::sqrt(d.x * d.x + d.z * d.z), d.y);
  float phi = std::atan2(d.x, -d.z);
  if (phi < 0.0f) phi += 2.0f * kPi;
  // φ can round to exactly 2π just below zero; wrap it back into the first column.
  const float u = phi * (0.5f * kInvPi);
  return {u < 1.0f ? u : 0.0f, theta * kInvPi};
}

}  // namespace lanes
