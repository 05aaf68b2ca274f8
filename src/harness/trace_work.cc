#include "harness/trace_work.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <limits>

#include "core/error.h"
#include "harness/ray_sets.h"

namespace lanes {

TraceWork PrepareTraceWork(const RayBatch& rays, RayKind kind, size_t batch_size) {
  LANES_CHECK(batch_size > 0);
  TraceWork work;
  work.kind = kind;
  work.batch_size = batch_size;
  work.records = rays.size();
  for (size_t i = 0; i < rays.size(); ++i)
    if (IsValidRay(rays, i)) work.record.push_back(uint32_t(i));
  work.rays = work.record.size();
  work.batches.resize((work.rays + batch_size - 1) / batch_size);
  for (size_t b = 0; b < work.batches.size(); ++b) {
    const size_t begin = b * batch_size, end = std::min(work.rays, begin + batch_size);
    RayBatch& batch = work.batches[b];
    batch.Resize(end - begin);
    for (size_t k = begin; k < end; ++k) batch.Set(k - begin, rays.Get(work.record[k]));
  }
  return work;
}

void TracePass(const Accel& accel, const TraceWork& work, TraceKernel kernel, TraceResults* out) {
  const size_t n = work.batches.size();
  if (work.occlusion()) {
    out->occluded.resize(n);
    tbb::parallel_for(size_t(0), n, [&](size_t b) { accel.Occluded(work.batches[b], &out->occluded[b], kernel); });
  } else {
    out->hits.resize(n);
    tbb::parallel_for(size_t(0), n, [&](size_t b) { accel.Intersect(work.batches[b], &out->hits[b], kernel); });
  }
}

void ResultOf(const TraceWork& work, const TraceResults& results, size_t ray, float* t, uint32_t* prim) {
  const size_t b = ray / work.batch_size, k = ray % work.batch_size;
  if (work.occlusion()) {
    *t = std::numeric_limits<float>::infinity();
    *prim = results.occluded[b][k];
  } else {
    *t = results.hits[b].t[k];
    *prim = results.hits[b].prim[k];
  }
}

}  // namespace lanes
