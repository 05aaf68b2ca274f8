#pragma once
// An orthonormal frame about a normal: shading directions live in local space with z = n.

#include <cmath>

#include "core/vec.h"

namespace lanes {

/// Orthonormal basis (s, t, n). Built with the branchless construction of Duff et al. 2017,
/// "Building an Orthonormal Basis, Revisited".
struct Frame {
  Vec3 s, t, n;

  Frame() : s(1, 0, 0), t(0, 1, 0), n(0, 0, 1) {}
  explicit Frame(Vec3 normal) : n(normal) {
    float sign = std::copysign(1.0f, n.z);
    float a = -1.0f / (sign + n.z);
    float b = n.x * n.y * a;
    s = Vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
    t = Vec3(b, sign + n.y * n.y * a, -n.y);
  }

  Vec3 ToLocal(Vec3 v) const { return {Dot(v, s), Dot(v, t), Dot(v, n)}; }
  Vec3 ToWorld(Vec3 v) const { return s * v.x + t * v.y + n * v.z; }
};

}  // namespace lanes
