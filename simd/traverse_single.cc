// The single traversal kernel, compiled for every Highway target (see trace_batch-inl.h).
// Contraction off before anything is included: the triangle test must round exactly as the
// scalar reference does (triangle_test-inl.h explains why), and every function of this file has
// to carry the same optimisation options for Highway's always-inline ops to inline.
#pragma GCC optimize("fp-contract=off")

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/traverse_single.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "simd/trace_batch-inl.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {

void TraceSingleBatch(const simd_detail::TraceRequest& q) {
  if (q.counts != nullptr) {
    traverse::SingleKernel(q, traverse::CountingWalkStats{q.counts});
  } else {
    traverse::SingleKernel(q, traverse::NoWalkStats{});
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace lanes {

HWY_EXPORT(TraceSingleBatch);

void simd_detail::RunSingleKernel(const TraceRequest& request) {
  HWY_DYNAMIC_DISPATCH(TraceSingleBatch)(request);
}

}  // namespace lanes
#endif  // HWY_ONCE
