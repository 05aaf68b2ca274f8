#pragma once
// The batch interface between the renderer and the acceleration structure: rays in, hits out,
// both structure-of-arrays. Integrators only ever talk to the tracer through these.

#include <cstdint>
#include <limits>
#include <vector>

#include "core/vec.h"

namespace lanes {

inline constexpr uint32_t kInvalidPrim = 0xFFFFFFFFu;

/// A single ray, for building batches and for tests.
struct Ray {
  Vec3 origin;
  Vec3 direction;
  float tnear = 0.0f;
  float tfar = std::numeric_limits<float>::infinity();
};

/// Rays as separate arrays. A ray is valid if tfar >= tnear; others are skipped (no hit).
struct RayBatch {
  std::vector<float> ox, oy, oz, dx, dy, dz, tnear, tfar;
  size_t size() const { return ox.size(); }
  void Resize(size_t n) {
    for (auto* a : {&ox, &oy, &oz, &dx, &dy, &dz, &tnear, &tfar}) a->resize(n);
  }
  void Set(size_t i, const Ray& r) {
    ox[i] = r.origin.x; oy[i] = r.origin.y; oz[i] = r.origin.z;
    dx[i] = r.direction.x; dy[i] = r.direction.y; dz[i] = r.direction.z;
    tnear[i] = r.tnear; tfar[i] = r.tfar;
  }
  Ray Get(size_t i) const {
    return {{ox[i], oy[i], oz[i]}, {dx[i], dy[i], dz[i]}, tnear[i], tfar[i]};
  }
};

/// Closest hits. prim is the scene-global triangle index (kInvalidPrim on a miss, with
/// t = +inf); u, v are the barycentrics of corners 1 and 2.
struct HitBatch {
  std::vector<float> t, u, v;
  std::vector<uint32_t> prim;

  size_t size() const { return t.size(); }
  void Resize(size_t n) { t.resize(n); u.resize(n); v.resize(n); prim.resize(n); }
};

}  // namespace lanes
