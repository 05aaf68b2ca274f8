#pragma once
// Photons stored for density estimation, looked up through a hashed uniform grid whose cell
// is the lookup radius, so a query visits at most the 3×3×3 cells around it.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/vec.h"

namespace lanes {

struct Photon {
  Vec3 p;       ///< where it landed
  Vec3 wi;      ///< unit direction back toward where it came from
  Vec3 power;   ///< flux it carries
};

class PhotonMap {
 public:
  /// Takes the photons (their order decides nothing but the order of a query's visits).
  PhotonMap(std::vector<Photon> photons, float radius);

  float radius() const { return radius_; }
  size_t size() const { return photons_.size(); }

  /// Calls visit(photon) for every photon within the radius of x, each exactly once.
  template <typename Visit>
  void ForEachNear(Vec3 x, Visit&& visit) const;

 private:
  uint32_t Bucket(int64_t ix, int64_t iy, int64_t iz) const;
  int64_t Cell(float c) const {
    // Clamped so that huge coordinates over a tiny radius cannot overflow the conversion.
    return int64_t(std::clamp(std::floor(double(c) * inv_cell_), -4e18, 4e18));
  }

  std::vector<Photon> photons_;      ///< sorted by bucket
  std::vector<uint32_t> bucket_start_;  ///< photons_[bucket_start_[b], bucket_start_[b+1]) are in bucket b
  float radius_;
  double inv_cell_;
  uint32_t mask_;
};

template <typename Visit>
void PhotonMap::ForEachNear(Vec3 x, Visit&& visit) const {
  if (photons_.empty()) return;
  const int64_t cx = Cell(x.x), cy = Cell(x.y), cz = Cell(x.z);
  // Neighbouring cells can share a bucket; visit each bucket once.
  uint32_t seen[27];
  int seen_count = 0;
  const float r2 = radius_ * radius_;
  for (int64_t dz = -1; dz <= 1; ++dz)
    for (int64_t dy = -1; dy <= 1; ++dy)
      for (int64_t dx = -1; dx <= 1; ++dx) {
        const uint32_t b = Bucket(cx + dx, cy + dy, cz + dz);
        bool duplicate = false;
        for (int i = 0; i < seen_count; ++i) duplicate |= seen[i] == b;
        if (duplicate) continue;
        seen[seen_count++] = b;
        for (uint32_t i = bucket_start_[b]; i < bucket_start_[b + 1]; ++i) {
          const Vec3 d = photons_[i].p - x;
          if (Dot(d, d) <= r2) visit(photons_[i]);
        }
      }
}

}  // namespace lanes
