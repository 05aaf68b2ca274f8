#pragma once
// Wide-BVH ray traversal kernels, compiled once per Highway target and chosen at run time.
// Plain C++: structure-of-arrays rays in, structure-of-arrays hits out; the per-target code
// lives in the simd/*-inl.h headers (trace_batch-inl.h includes the rest).

#include <cstddef>
#include <cstdint>

#include "simd/wide_bvh_layout.h"

namespace lanes {

/// How a batch is walked.
enum class SimdKernel {
  /// One ray at a time: a node's children (or a block's triangles) in the SIMD lanes.
  kSingle,
  /// K consecutive rays in the lanes, one child box or triangle at a time (Wald et al. 2001,
  /// "Interactive Rendering with Coherent Ray Tracing"), with an active-ray mask per node.
  kPacket4,
  kPacket8,
  kPacket16,
  /// Packets that hand their rays to single-ray traversal below any node that few of them
  /// still enter (Benthin et al. 2012, "Combining Single and Packet-Ray Tracing for
  /// Arbitrary Ray Distributions on the Intel MIC Architecture").
  kHybrid,
  /// The hybrid kernel with 32-ray packets: for runs of camera rays through one pixel, whose
  /// frustum stays as narrow at 32 rays as at 16, for half the per-node work per ray.
  kHybrid32,
};

/// Rays per packet of SimdKernel::kHybrid32, and the shortest coherent run (TraceOptions::
/// coherent_run) for which the automatic kernel picks it.
inline constexpr uint32_t kHybrid32Rays = 32;

/// Rays as separate arrays (the layout of RayBatch). A ray is traced when tfar >= tnear and
/// its origin and direction are finite with a non-zero direction; other rays miss.
struct RaySpans {
  const float* ox = nullptr;
  const float* oy = nullptr;
  const float* oz = nullptr;
  const float* dx = nullptr;
  const float* dy = nullptr;
  const float* dz = nullptr;
  const float* tnear = nullptr;
  const float* tfar = nullptr;
  size_t count = 0;
};

/// Where closest hits go: t (+inf on a miss), barycentrics u, v of corners 1 and 2 (0 on a
/// miss) and the primitive id (kPaddingPrim, i.e. kInvalidPrim, on a miss).
struct HitSpans {
  float* t = nullptr;
  float* u = nullptr;
  float* v = nullptr;
  uint32_t* prim = nullptr;
};

/// Closest hit in [tnear, tfar] of every ray; of hits at exactly the same t the lowest
/// primitive id wins, so every kernel and target returns the same hits as the scalar
/// brute-force reference. One dynamic dispatch per call. `hybrid_switch_threshold`: active
/// rays at or below which the hybrid kernels finish a node's subtree with single-ray
/// traversal of each of them (packets whose rays point into different octants go single
/// from the root whatever it is); the other kernels ignore it.
void TraceClosest(const WideBvhView& bvh, const RaySpans& rays, SimdKernel kernel,
                  int hybrid_switch_threshold, const HitSpans& hits);

/// occluded[i] = 1 if ray i hits anything in [tnear, tfar], else 0.
void TraceAny(const WideBvhView& bvh, const RaySpans& rays, SimdKernel kernel,
              int hybrid_switch_threshold, uint8_t* occluded);

/// What single-ray walks visited, summed over rays: the work a tree asks of single-ray
/// traversal, counted rather than timed.
struct TraceCounts {
  uint64_t rays = 0;       ///< valid rays walked
  uint64_t nodes = 0;      ///< interior nodes whose child boxes were tested
  uint64_t leaves = 0;     ///< leaves whose triangles were tested
  uint64_t triangles = 0;  ///< triangles tested (padding lanes not counted; shapes count too)
};

/// TraceClosest through the single-ray kernel (SimdKernel::kSingle), adding what each valid
/// ray's walk visited to `counts`; an empty tree counts nothing.
void CountClosest(const WideBvhView& bvh, const RaySpans& rays, const HitSpans& hits,
                  TraceCounts* counts);

/// TraceAny through the single-ray kernel, counting as CountClosest does.
void CountAny(const WideBvhView& bvh, const RaySpans& rays, uint8_t* occluded,
              TraceCounts* counts);

}  // namespace lanes
