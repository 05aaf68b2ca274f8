// Public entry points of the traversal kernels: one dynamic dispatch per batch, in the
// kernel's own translation unit (traverse_single.cc, traverse_packet*.cc,
// traverse_hybrid.cc).
#include "simd/traverse.h"

#include <iterator>

#include "simd/traverse_internal.h"

namespace lanes {
namespace {

// Each kernel's dispatch, in SimdKernel's order.
constexpr void (*kKernels[])(const simd_detail::TraceRequest&) = {
    simd_detail::RunSingleKernel,   simd_detail::RunPacket4Kernel, simd_detail::RunPacket8Kernel,
    simd_detail::RunPacket16Kernel, simd_detail::RunHybridKernel,  simd_detail::RunHybrid32Kernel,
};
static_assert(std::size(kKernels) == size_t(SimdKernel::kHybrid32) + 1);

void Run(const simd_detail::TraceRequest& request, SimdKernel kernel) {
  if (request.rays.count != 0) kKernels[size_t(kernel)](request);
}

}  // namespace

void TraceClosest(const WideBvhView& bvh, const RaySpans& rays, SimdKernel kernel,
                  int hybrid_switch_threshold, const HitSpans& hits) {
  simd_detail::TraceRequest request;
  request.bvh = bvh;
  request.rays = rays;
  request.hits = hits;
  request.switch_threshold = hybrid_switch_threshold;
  Run(request, kernel);
}

void TraceAny(const WideBvhView& bvh, const RaySpans& rays, SimdKernel kernel,
              int hybrid_switch_threshold, uint8_t* occluded) {
  simd_detail::TraceRequest request;
  request.bvh = bvh;
  request.rays = rays;
  request.occluded = occluded;
  request.any_hit = true;
  request.switch_threshold = hybrid_switch_threshold;
  Run(request, kernel);
}

void CountClosest(const WideBvhView& bvh, const RaySpans& rays, const HitSpans& hits,
                  TraceCounts* counts) {
  simd_detail::TraceRequest request;
  request.bvh = bvh;
  request.rays = rays;
  request.hits = hits;
  // An empty tree's root stands for no leaf: nothing is walked.
  if (bvh.root != kEmptyChild) request.counts = counts;
  Run(request, SimdKernel::kSingle);
}

void CountAny(const WideBvhView& bvh, const RaySpans& rays, uint8_t* occluded,
              TraceCounts* counts) {
  simd_detail::TraceRequest request;
  request.bvh = bvh;
  request.rays = rays;
  request.occluded = occluded;
  request.any_hit = true;
  if (bvh.root != kEmptyChild) request.counts = counts;
  Run(request, SimdKernel::kSingle);
}

}  // namespace lanes
