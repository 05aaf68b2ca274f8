#pragma once
// The photon mapper's range scans: distance tests of a run of stored photons against a query
// point, vectorised over the photons. Plain C++: Highway types stay inside simd/.

#include <cstddef>
#include <cstdint>

#include "core/vec.h"

namespace lanes {

/// A photon map's photons as structure of arrays: position, unit direction back toward where
/// each came from, and power. All arrays have the same length.
struct PhotonArrays {
  const float *x = nullptr, *y = nullptr, *z = nullptr;
  const float *wx = nullptr, *wy = nullptr, *wz = nullptr;
  const float *r = nullptr, *g = nullptr, *b = nullptr;
};

/// What SumPhotonPower adds up: the power of the photons within the radius, split by the side
/// of the plane through the query point with normal n that each photon's direction points to
/// (dot(w, n) > 0: above; < 0: below; = 0 counts in neither).
struct PhotonPowerSums {
  Vec3 above{0.0f}, below{0.0f};
};

/// Adds the photons [begin, end) with |p − q|² <= radius2 to *sums. Enough for any BSDF whose
/// value depends only on the side of the surface the photon arrives from (Lambertian): the
/// estimate is then f_above·above + f_below·below. One dynamic dispatch per call; sums are in
/// float, lane by lane, so their rounding differs from a one-photon-at-a-time loop.
void SumPhotonPower(const PhotonArrays& photons, uint32_t begin, uint32_t end, Vec3 q, Vec3 n, float radius2,
                    PhotonPowerSums* sums);

/// Writes to out the indices i in [begin, end), ascending, of the photons with
/// |p − q|² <= radius2, and returns how many. out must have room for end − begin indices.
size_t SelectNearPhotons(const PhotonArrays& photons, uint32_t begin, uint32_t end, Vec3 q, float radius2,
                         uint32_t* out);

}  // namespace lanes
