#include "render/integrators/photon_map.h"

#include <algorithm>
#include <cmath>

namespace lanes {

PhotonMap::PhotonMap(std::vector<Photon> photons, float radius) : radius_(radius), inv_cell_(1.0f / radius) {
  // About two buckets per photon keeps chains short without a big table.
  uint32_t buckets = 1;
  while (buckets < 2 * photons.size() && buckets < (1u << 30)) buckets <<= 1;
  mask_ = buckets - 1;
  bucket_start_.assign(size_t(buckets) + 1, 0);
  std::vector<uint32_t> bucket_of(photons.size());
  for (size_t i = 0; i < photons.size(); ++i) {
    const Vec3 p = photons[i].p;
    bucket_of[i] = Bucket(Cell(p.x), Cell(p.y), Cell(p.z));
    ++bucket_start_[bucket_of[i] + 1];
  }
  for (size_t b = 0; b < buckets; ++b) bucket_start_[b + 1] += bucket_start_[b];
  // A counting sort: stable, so the layout depends only on the input order.
  std::vector<uint32_t> cursor(bucket_start_.begin(), bucket_start_.end() - 1);
  photons_.resize(photons.size());
  for (size_t i = 0; i < photons.size(); ++i) photons_[cursor[bucket_of[i]]++] = photons[i];
}

uint32_t PhotonMap::Bucket(int64_t ix, int64_t iy, int64_t iz) const {
  // Teschner et al. 2003, "Optimized Spatial Hashing for Collision Detection of Deformable Objects".
  const uint64_t h = (uint64_t(ix) * 73856093ull) ^ (uint64_t(iy) * 19349663ull) ^ (uint64_t(iz) * 83492791ull);
  return uint32_t(h ^ (h >> 29)) & mask_;
}

}  // namespace lanes
