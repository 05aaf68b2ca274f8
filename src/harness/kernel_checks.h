#pragma once
// The kernels' hits checked against the brute-force reference: the check every benchmark runs
// before it times, and the small every-configuration sweep of the tests and lanes_bench.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "geometry/mesh_soa.h"
#include "harness/trace_work.h"

namespace lanes {

/// Brute-force answers for an evenly strided subset of a work's rays.
struct ReferenceSubset {
  std::vector<size_t> rays;     ///< compacted ray indices
  std::vector<float> t;         ///< closest t (+inf on a miss; +inf for shadow sets)
  std::vector<uint32_t> prim;   ///< closest prim (kInvalidPrim on a miss), or 0 / 1 occluded
};
/// The reference for at most `max_rays` rays of `work` (all when it has fewer), computed in
/// parallel with BruteForceClosest / BruteForceAny over `mesh`.
ReferenceSubset ComputeReference(const MeshSoA& mesh, const TraceWork& work, size_t max_rays);
/// How many subset rays brute force can check in about a second over `triangles` triangles.
size_t ReferenceBudget(uint64_t triangles);

/// What counts as agreeing: the same prim (or occlusion flag), or, at a different prim, a hit
/// distance within t_tolerance (relative) of the reference's, which is a tie that float
/// rounding may break either way; at most max_mismatch_fraction of rays may disagree.
struct CheckTolerance {
  double t_tolerance = 1e-5;
  double max_mismatch_fraction = 0.0;
};
/// The outcome of a check.
struct CheckResult {
  bool ok = true;
  size_t checked = 0, mismatches = 0;
  std::string message;  ///< empty when ok; else counts and the first disagreement
};
/// Compares answers got(ray, &t, &prim) with the reference.
CheckResult CheckHits(const ReferenceSubset& reference, bool occlusion,
                      const std::function<void(size_t, float*, uint32_t*)>& got,
                      const CheckTolerance& tolerance = {});
/// Compares a pass of `work` with the reference (exactly, ties aside: lanes' kernels share
/// the reference's watertight test and tie-break).
CheckResult CheckTrace(const TraceWork& work, const TraceResults& results, const ReferenceSubset& reference);

/// The kernels a sweep covers: every named kernel, or all but kAuto.
std::vector<TraceKernel> AllTraceKernels(bool with_auto);
/// BVH widths the facade accepts.
inline constexpr int kBvhWidths[] = {2, 4, 8, 16};

/// The small every-configuration check: a generated mesh of `triangles`, width x height rays
/// of each kind, every BVH width, every available SIMD target and every kernel against brute
/// force over all rays. Returns the failures (empty when all agree) and counts what ran in
/// *configurations. Leaves SIMD dispatch on "auto".
struct QuickCheckOptions {
  uint64_t triangles = 10000;
  int width = 48, height = 32;
};
std::vector<std::string> RunQuickChecks(const QuickCheckOptions& options, int* configurations = nullptr);

}  // namespace lanes
