// The packet4 traversal kernel, compiled for every Highway target (see trace_batch-inl.h).
// Contraction off before anything is included: the triangle test must round exactly as the
// scalar reference does (triangle_test-inl.h explains why), and every function of this file
// has to carry the same optimisation options for Highway's always-inline ops to inline.
#pragma GCC optimize("fp-contract=off")

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/traverse_packet4.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "simd/kernel_entry.h"
#include "simd/trace_batch-inl.h"

LANES_TRAVERSAL_KERNEL(TracePacket4Batch, traverse::PacketKernel<4, false>(q));

#if HWY_ONCE
LANES_TRAVERSAL_DISPATCH(TracePacket4Batch, RunPacket4Kernel)
#endif  // HWY_ONCE
