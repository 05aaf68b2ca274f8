#pragma once
// Axis-aligned bounding box in world space.

#include <limits>

#include "core/vec.h"

namespace lanes {

/// An axis-aligned box; the default one is empty (min = +inf, max = -inf) so Extend() works.
struct BBox {
  Vec3 min{std::numeric_limits<float>::infinity()};
  Vec3 max{-std::numeric_limits<float>::infinity()};

  void Extend(Vec3 p) { min = Min(min, p); max = Max(max, p); }
  void Extend(const BBox& b) { min = Min(min, b.min); max = Max(max, b.max); }
  bool Empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
  Vec3 Extent() const { return max - min; }
  Vec3 Center() const { return (min + max) * 0.5f; }
  /// Half the surface area (the SAH only needs ratios); 0 for an empty box.
  float HalfArea() const {
    if (Empty()) return 0.0f;
    Vec3 e = Extent();
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
  int LongestAxis() const {
    Vec3 e = Extent();
    return (e.x >= e.y && e.x >= e.z) ? 0 : (e.y >= e.z ? 1 : 2);
  }
};

}  // namespace lanes
