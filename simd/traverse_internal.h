#pragma once
// The seam between the public traversal entry points (traverse.cc) and the per-kernel
// translation units (traverse_single.cc, traverse_packet*.cc, traverse_hybrid.cc), each of
// which compiles its kernel for every Highway target and dispatches once per call.
// Internal to simd/.

#include <cstdint>

#include "simd/traverse.h"
#include "simd/wide_bvh_layout.h"

namespace lanes::simd_detail {

/// One batch query, as the kernels take it.
struct TraceRequest {
  WideBvhView bvh;
  RaySpans rays;
  HitSpans hits;                ///< closest-hit queries
  uint8_t* occluded = nullptr;  ///< any-hit queries
  bool any_hit = false;
  int switch_threshold = 0;  ///< hybrid only
  TraceCounts* counts = nullptr;  ///< single-ray kernel only: where its walks are counted
};

void RunSingleKernel(const TraceRequest& request);
void RunPacket4Kernel(const TraceRequest& request);
void RunPacket8Kernel(const TraceRequest& request);
void RunPacket16Kernel(const TraceRequest& request);
void RunHybridKernel(const TraceRequest& request);
void RunHybrid32Kernel(const TraceRequest& request);

}  // namespace lanes::simd_detail
