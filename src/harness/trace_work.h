#pragma once
// A ray set split into batches for timing and checking, and one parallel pass over it.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "accel/accel.h"
#include "core/ray_batch.h"
#include "io/ray_file.h"

namespace lanes {

/// A ray set ready to be timed: the valid rays only (invalid records cost nothing in a
/// renderer, which compacts its paths), split into batches that are traced in parallel.
struct TraceWork {
  RayKind kind = RayKind::kPrimary;
  size_t batch_size = 4096;
  std::vector<RayBatch> batches;
  std::vector<uint32_t> record;  ///< the input record of each compacted ray
  size_t rays = 0;               ///< valid rays (sum of batch sizes)
  size_t records = 0;            ///< input records, valid or not

  bool occlusion() const { return IsOcclusionKind(kind); }
  Ray Get(size_t ray) const { return batches[ray / batch_size].Get(ray % batch_size); }
};
TraceWork PrepareTraceWork(const RayBatch& rays, RayKind kind, size_t batch_size = 4096);

/// One pass's answers, per batch (kept between passes so timed passes do not allocate).
struct TraceResults {
  std::vector<HitBatch> hits;                   ///< closest-hit sets
  std::vector<std::vector<uint8_t>> occluded;   ///< shadow sets
};

/// Traces every batch of `work` once, batches in parallel over the current oneTBB arena:
/// Intersect for closest-hit sets, Occluded for shadow sets.
void TracePass(const Accel& accel, const TraceWork& work, TraceKernel kernel, TraceResults* out);

/// Hit `ray` (a compacted index) of a pass: t and prim, or for shadow sets prim = 0 / 1.
void ResultOf(const TraceWork& work, const TraceResults& results, size_t ray, float* t, uint32_t* prim);

}  // namespace lanes
