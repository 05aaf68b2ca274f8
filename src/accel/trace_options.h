#pragma once
// How a batch of rays is traced, chosen per call: nothing here changes the hits.

#include <cstddef>
#include <cstdint>

namespace lanes {

/// Per-call choices of how rays are traced; none of them changes the hits.
struct TraceOptions {
  /// A promise about the rays' order: they come in runs of this many from index 0 on that
  /// start at one point and head through one pixel (a camera's samples of a pixel, next to
  /// each other, as the renderer batches them); 0 promises nothing. The automatic kernel
  /// traces runs of 32 or more as 32-ray packets.
  uint32_t coherent_run = 0;
  /// Active rays at or below which the hybrid kernel finishes a node's subtree with
  /// single-ray traversal of each of them. 1 by measurement on the dragon's primary, shadow
  /// and diffuse rays (0 did as well; larger values lost): with the frustum pre-test and
  /// per-ray tests of sparsely hit leaves a packet stays cheap down to a couple of rays, and
  /// a single remaining ray is better off alone. Tests and benchmarks sweep it.
  int hybrid_switch_threshold = 1;
  /// Sort the batch by direction octant and origin (accel/ray_order.h) before tracing it,
  /// for batches in no useful order (a wavefront's bounces); the hits come back in the
  /// caller's order. Ignored below kReorderMinRays rays, where sorting cannot pay.
  bool reorder = false;
};

/// The smallest batch TraceOptions::reorder sorts.
inline constexpr size_t kReorderMinRays = 256;

}  // namespace lanes
