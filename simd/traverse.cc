// Public entry points of the traversal kernels: one dynamic dispatch per batch, in the
// kernel's own translation unit (traverse_single.cc, traverse_packet*.cc,
// traverse_hybrid.cc).
#include "simd/traverse.h"

#include <atomic>

#include "simd/traverse_internal.h"

namespace lanes {
namespace {

// Swept over 0, 1, 2, 3, 4, 6 on the dragon's 1024^2 primary, shadow and diffuse rays (BVH8,
// AVX-512, 2 threads): 0 and 1 were best and equal within noise on all three (47 Mrays/s
// primary, 17 shadow, 6 diffuse), 4 lost 10% on primary and shadow rays, 6 lost 15%. With
// the frustum pre-test and per-ray tests of sparsely hit leaves, a packet stays cheap down
// to a couple of rays; a single remaining ray is better off alone.
std::atomic<int> g_switch_threshold{1};

void Run(simd_detail::TraceRequest& request, SimdKernel kernel) {
  if (request.rays.count == 0) return;
  switch (kernel) {
    case SimdKernel::kSingle:
      return simd_detail::RunSingleKernel(request);
    case SimdKernel::kPacket4:
      return simd_detail::RunPacket4Kernel(request);
    case SimdKernel::kPacket8:
      return simd_detail::RunPacket8Kernel(request);
    case SimdKernel::kPacket16:
      return simd_detail::RunPacket16Kernel(request);
    case SimdKernel::kHybrid:
      request.switch_threshold = g_switch_threshold.load(std::memory_order_relaxed);
      return simd_detail::RunHybridKernel(request);
    case SimdKernel::kHybrid32:
      request.switch_threshold = g_switch_threshold.load(std::memory_order_relaxed);
      return simd_detail::RunHybrid32Kernel(request);
  }
}

}  // namespace

void TraceClosest(const WideBvhView& bvh, const RaySpans& rays, SimdKernel kernel,
                  const HitSpans& hits) {
  simd_detail::TraceRequest request;
  request.bvh = bvh;
  request.rays = rays;
  request.hits = hits;
  Run(request, kernel);
}

void TraceAny(const WideBvhView& bvh, const RaySpans& rays, SimdKernel kernel, uint8_t* occluded) {
  simd_detail::TraceRequest request;
  request.bvh = bvh;
  request.rays = rays;
  request.occluded = occluded;
  request.any_hit = true;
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

void SetHybridSwitchThreshold(int active_rays) {
  g_switch_threshold.store(active_rays, std::memory_order_relaxed);
}

int HybridSwitchThreshold() { return g_switch_threshold.load(std::memory_order_relaxed); }

}  // namespace lanes
