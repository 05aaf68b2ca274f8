#pragma once
// Embree 3, the yardstick (DESIGN.md): the same mesh and the same compacted ray batches as
// lanes traces, through rtcIntersect1 / rtcIntersect4/8/16 (rtcOccluded* for shadow rays),
// with answers written into the same TraceResults so the same checks apply. Only built with
// LANES_HAVE_EMBREE; the renderer never links Embree.

#if defined(LANES_HAVE_EMBREE)

#include <embree3/rtcore.h>

#include <atomic>
#include <cstdint>
#include <string>

#include "geometry/mesh_soa.h"
#include "harness/kernel_checks.h"
#include "harness/trace_work.h"

namespace lanes::bench {

/// Embree's widths: 1 (rtcIntersect1) or a packet of 4, 8, 16.
inline constexpr int kEmbreeWidths[] = {1, 4, 8, 16};

/// "rtcIntersect8", "rtcOccluded1", ...
std::string EmbreeCallName(int packet, bool occlusion);

/// The Embree figure a lanes kernel is compared with: single -> rtcIntersect1, packetK ->
/// rtcIntersectK, hybrid -> Embree's best packet width (its packet kernels are hybrid ones),
/// auto -> Embree's best of all. `mrays[i]` is Embree's figure for kEmbreeWidths[i].
double EmbreePeer(TraceKernel kernel, const double mrays[4]);
/// The index into kEmbreeWidths of the call EmbreePeer picks.
int EmbreePeerIndex(TraceKernel kernel, const double mrays[4]);
/// What EmbreePeer compares with, for table notes.
std::string EmbreePeerRule();

/// An Embree device; threads = 0 uses all hardware threads (for commits; traversal runs on
/// the caller's threads). Errors are printed and kept for error().
class EmbreeDevice {
 public:
  explicit EmbreeDevice(int threads = 0);
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;
  RTCDevice get() const { return device_; }
  /// Version and the packet widths it has native kernels for, e.g. "Embree 3.13.5 (native 4/8/16)".
  std::string Describe() const;
  /// Bytes Embree holds now, as its memory monitor reports allocations and frees.
  int64_t allocated_bytes() const { return allocated_.load(); }

 private:
  static bool OnMemory(void* device, ssize_t bytes, bool post);
  RTCDevice device_;
  std::atomic<int64_t> allocated_{0};
};

/// One triangle geometry holding a copy of `mesh`, RTC_BUILD_QUALITY_MEDIUM, default scene
/// flags (Embree as commonly configured: not the slower robust mode).
class EmbreeScene {
 public:
  EmbreeScene(const EmbreeDevice& device, const MeshSoA& mesh);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;
  /// Builds the BVH (rtcCommitScene); returns its wall time in ms. Throws Error on failure.
  double Commit();
  RTCScene get() const { return scene_; }
  /// What the last Commit() left allocated: the BVH, its triangle leaves and whatever else
  /// the build keeps (the mesh buffers were allocated before and do not count).
  int64_t bvh_bytes() const { return bvh_bytes_; }

 private:
  const EmbreeDevice& owner_;
  RTCDevice device_;
  RTCScene scene_;
  int64_t bvh_bytes_ = 0;
};

/// One pass over every batch of `work` (batches in parallel, like lanes' TracePass) with
/// rays of `packet` lanes; answers land in `out` as TracePass leaves them.
void EmbreeTracePass(const EmbreeScene& scene, const TraceWork& work, int packet, TraceResults* out);

/// Embree against brute force: Embree's default triangle test is not watertight, so rays
/// through shared edges and vertices may miss or pick the neighbour; a handful of them is
/// expected, more means the set-up is wrong.
inline constexpr CheckTolerance kEmbreeTolerance{1e-4, 0.002};

}  // namespace lanes::bench

#endif  // LANES_HAVE_EMBREE
