// The hybrid traversal kernel, compiled for every Highway target (see trace_batch-inl.h).
// Contraction off before anything is included: the triangle test must round exactly as the
// scalar reference does (triangle_test-inl.h explains why), and every function of this file has
// to carry the same optimisation options for Highway's always-inline ops to inline.
#pragma GCC optimize("fp-contract=off")

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/traverse_hybrid.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "simd/trace_batch-inl.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {

// Rays per hybrid packet. 16 on every target: on the dragon's primary and shadow rays it
// beat 8 on AVX2 as well as on AVX-512 (a 16-ray frustum culls as well as an 8-ray one,
// for half the per-node overhead per ray), and rays that go separate ways leave the
// packet anyway.
constexpr int kHybridPacketSize = 16;

void TraceHybridBatch(const simd_detail::TraceRequest& q) {
  traverse::PacketKernel<kHybridPacketSize, true>(q);
}

// 32 rays a packet, for runs of camera rays through one pixel (RayBatch::coherent_run): on the
// dragon scene's 32 samples a pixel it rendered 12% faster than 16 (266-273 against 303-305
// ms), while on rays one per pixel it lost 5% on primary and 7% on shadow rays.
void TraceHybrid32Batch(const simd_detail::TraceRequest& q) {
  traverse::PacketKernel<int(kHybrid32Rays), true>(q);
}

}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace lanes {

HWY_EXPORT(TraceHybridBatch);
HWY_EXPORT(TraceHybrid32Batch);

void simd_detail::RunHybridKernel(const TraceRequest& request) {
  HWY_DYNAMIC_DISPATCH(TraceHybridBatch)(request);
}

void simd_detail::RunHybrid32Kernel(const TraceRequest& request) {
  HWY_DYNAMIC_DISPATCH(TraceHybrid32Batch)(request);
}

}  // namespace lanes
#endif  // HWY_ONCE
