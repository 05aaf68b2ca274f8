// The hybrid traversal kernels, compiled for every Highway target (see trace_batch-inl.h).
// Contraction off before anything is included: the triangle test must round exactly as the
// scalar reference does (triangle_test-inl.h explains why), and every function of this file
// has to carry the same optimisation options for Highway's always-inline ops to inline.
#pragma GCC optimize("fp-contract=off")

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/traverse_hybrid.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "simd/kernel_entry.h"
#include "simd/trace_batch-inl.h"

// Rays per hybrid packet: 16 on every target, AVX2 as well as AVX-512. A 16-ray frustum
// culls as well as an 8-ray one, for half the per-node overhead per ray, and rays that go
// separate ways leave the packet anyway.
LANES_TRAVERSAL_KERNEL(TraceHybridBatch, traverse::PacketKernel<16, true>(q));

// 32 rays a packet, for runs of camera rays through one pixel (TraceOptions::coherent_run):
// their frustum stays as narrow at 32 rays as at 16, which halves the per-node work per ray;
// rays one per pixel are traced faster in 16-ray packets.
LANES_TRAVERSAL_KERNEL(TraceHybrid32Batch, traverse::PacketKernel<int(kHybrid32Rays), true>(q));

#if HWY_ONCE
LANES_TRAVERSAL_DISPATCH(TraceHybridBatch, RunHybridKernel)
LANES_TRAVERSAL_DISPATCH(TraceHybrid32Batch, RunHybrid32Kernel)
#endif  // HWY_ONCE
