#include "accel/ray_order.h"

#include <algorithm>
#include <cmath>

#include "core/radix_sort.h"

namespace lanes {
namespace {

constexpr int kBitsPerAxis = 10;

/// x's low 10 bits spread to every third bit (bit i to bit 3i).
uint32_t SpreadBits(uint32_t x) {
  x &= 0x3ff;
  x = (x | (x << 16)) & 0x030000ff;
  x = (x | (x << 8)) & 0x0300f00f;
  x = (x | (x << 4)) & 0x030c30c3;
  x = (x | (x << 2)) & 0x09249249;
  return x;
}

}  // namespace

void SortRaysForCoherence(const RayBatch& rays, std::vector<uint32_t>* order) {
  const size_t n = rays.size();
  float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  const std::vector<float>* origin[3] = {&rays.ox, &rays.oy, &rays.oz};
  for (int a = 0; a < 3; ++a)
    for (float v : *origin[a])
      if (std::isfinite(v)) {
        lo[a] = std::min(lo[a], v);
        hi[a] = std::max(hi[a], v);
      }
  float scale[3];
  for (int a = 0; a < 3; ++a) {
    const float extent = hi[a] - lo[a];
    scale[a] = extent > 0 && std::isfinite(extent) ? float((1 << kBitsPerAxis) - 1) / extent : 0.0f;
  }
  // Keys: octant in bits 30-32, Morton code below (33 bits).
  std::vector<uint64_t> keys(n);
  for (size_t i = 0; i < n; ++i) {
    const uint64_t octant = (rays.dx[i] < 0 ? 1u : 0u) | (rays.dy[i] < 0 ? 2u : 0u) | (rays.dz[i] < 0 ? 4u : 0u);
    uint32_t morton = (1u << 30) - 1;  // a non-finite origin: last
    const float o[3] = {rays.ox[i], rays.oy[i], rays.oz[i]};
    if (std::isfinite(o[0]) && std::isfinite(o[1]) && std::isfinite(o[2])) {
      morton = 0;
      for (int a = 0; a < 3; ++a) {
        const float q = std::clamp((o[a] - lo[a]) * scale[a], 0.0f, float((1 << kBitsPerAxis) - 1));
        morton |= SpreadBits(uint32_t(q)) << a;
      }
    }
    keys[i] = octant << 30 | morton;
  }
  SortIndicesByKey(keys, order);
}

void GatherRays(const RayBatch& rays, const std::vector<uint32_t>& order, RayBatch* out) {
  out->Resize(order.size());
  for (size_t j = 0; j < order.size(); ++j) {
    const uint32_t i = order[j];
    out->ox[j] = rays.ox[i];
    out->oy[j] = rays.oy[i];
    out->oz[j] = rays.oz[i];
    out->dx[j] = rays.dx[i];
    out->dy[j] = rays.dy[i];
    out->dz[j] = rays.dz[i];
    out->tnear[j] = rays.tnear[i];
    out->tfar[j] = rays.tfar[i];
  }
}

}  // namespace lanes
