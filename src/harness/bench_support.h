#pragma once
// What the trace benchmarks, `lanes trace`, `lanes bench-simd` and their tests share: a mesh
// generator, ray sets prepared for timing, a median-of-passes timer, checking hits against the
// brute-force reference, and the SIMD width comparison table. It lives in the renderer's
// library (not bench/) so the tests and the command line can run the very same checks.

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "core/ray_batch.h"
#include "geometry/mesh_soa.h"
#include "io/ray_file.h"
#include "harness/ray_sets.h"

namespace lanes {

// ---- Generated meshes ----------------------------------------------------------------------

/// A closed, star-shaped "asteroid" of about `target_triangles` triangles (12 n^2 for the
/// nearest n): an equal-angle cube-sphere with n x n quads per face, its radius displaced by
/// fractal value noise. Triangles come in grid order, so neighbours in memory are neighbours
/// in space as in scanned meshes; shared vertices are shared, so it is watertight; radial
/// displacement keeps it free of self-intersections. Deterministic for a seed.
MeshSoA GenerateBlobMesh(uint64_t target_triangles, uint64_t seed = 7);

/// "10k", "1M", "4M": a triangle count in the short form benchmark names use.
std::string ShortCount(uint64_t n);

// ---- Timing ----------------------------------------------------------------------------------

/// A ray set ready to be timed: the valid rays only (invalid records cost nothing in a
/// renderer, which compacts its paths), split into batches that are traced in parallel.
struct TraceWork {
  RayKind kind = RayKind::kPrimary;
  size_t batch_size = 4096;
  std::vector<RayBatch> batches;
  std::vector<uint32_t> record;  ///< the input record of each compacted ray
  size_t rays = 0;               ///< valid rays (sum of batch sizes)
  size_t records = 0;            ///< input records, valid or not

  bool occlusion() const { return IsOcclusionKind(kind); }
  Ray Get(size_t ray) const { return batches[ray / batch_size].Get(ray % batch_size); }
};
TraceWork PrepareTraceWork(const RayBatch& rays, RayKind kind, size_t batch_size = 4096);

/// One pass's answers, per batch (kept between passes so timed passes do not allocate).
struct TraceResults {
  std::vector<HitBatch> hits;                   ///< closest-hit sets
  std::vector<std::vector<uint8_t>> occluded;   ///< shadow sets
};

/// Traces every batch of `work` once, batches in parallel over the current oneTBB arena:
/// Intersect for closest-hit sets, Occluded for shadow sets.
void TracePass(const Accel& accel, const TraceWork& work, TraceKernel kernel, TraceResults* out);

/// Hit `ray` (a compacted index) of a pass: t and prim, or for shadow sets prim = 0 / 1.
void ResultOf(const TraceWork& work, const TraceResults& results, size_t ray, float* t, uint32_t* prim);

/// Passes are repeated until both bounds are reached.
struct TimingOptions {
  double min_seconds = 0.3;
  int min_passes = 3;
};

/// The median pass, which a stray slow pass (page faults, another process) cannot move.
struct TraceTiming {
  int passes = 0;
  double median_s = 0, min_s = 0, max_s = 0, total_s = 0;
  double mrays_per_s = 0;  ///< rays / median_s / 1e6
};
/// Times `pass` (which traces `rays` rays).
TraceTiming TimePasses(const std::function<void()>& pass, size_t rays, const TimingOptions& options);
/// Times TracePass; `results` holds the last pass's answers.
TraceTiming TimeTrace(const Accel& accel, const TraceWork& work, TraceKernel kernel,
                      TraceResults* results, const TimingOptions& options);

// ---- Checking --------------------------------------------------------------------------------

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

// ---- SIMD width comparison -------------------------------------------------------------------

struct SimdTableOptions {
  int width = 512, height = 512;   ///< rays per kind = width x height records
  /// One tree for every target, so only the SIMD width varies; the renderer's by default.
  int bvh_width = AccelOptions{}.bvh_width;
  uint64_t seed = 1;
  TimingOptions timing;
  /// Called with a line per measurement while the sweep runs (may be empty).
  std::function<void(const std::string&)> progress;
};

/// One measurement: a target traces one ray kind with one kernel.
struct SimdTableRow {
  std::string target;        ///< ForceSimdTarget name ("avx2")
  std::string target_name;   ///< Highway's name ("AVX2")
  int lanes = 1;             ///< float lanes of that target
  RayKind kind = RayKind::kPrimary;
  TraceKernel kernel = TraceKernel::kSingle;
  double mrays_per_s = 0;
  double speedup_vs_scalar = 0;
  /// Filled in by lanes_bench only (the renderer never links Embree); NaN otherwise.
  double embree_mrays_per_s = std::numeric_limits<double>::quiet_NaN();
  double vs_embree = std::numeric_limits<double>::quiet_NaN();
};

struct SimdTable {
  std::string mesh;
  uint64_t triangles = 0;
  int width = 0, height = 0, bvh_width = 0, threads = 0;
  std::vector<std::string> embree_notes;  ///< how Embree figures were made, if any
  std::vector<SimdTableRow> rows;
};

/// Everything a sweep traces, built once: the tree, the rays of each kind, the references.
struct SimdBench {
  const MeshSoA* mesh = nullptr;
  std::optional<Accel> accel;  ///< optional only because Accel has no empty state
  TraceWork work[3];          ///< by RayKind
  ReferenceSubset reference[3];
};
/// Builds the tree with options.bvh_width, makes the three ray sets and their references.
SimdBench PrepareSimdBench(const MeshSoA& mesh, const SimdTableOptions& options);
/// For every available target (forced in turn, best first), every ray kind and every kernel
/// but auto: checks a pass against the reference (throws Error on a mismatch), then times it.
/// Leaves SIMD dispatch on "auto".
SimdTable MeasureSimdTable(const SimdBench& bench, const SimdTableOptions& options);

/// The table for a terminal: one block per ray kind, a row per target, a column per kernel,
/// each cell "Mrays/s (speed-up over scalar)"; with Embree figures, an Embree row and the ratios.
std::string FormatSimdTable(const SimdTable& table);
/// One line per row: kind,target,hwy_target,lanes,kernel,mrays_per_s,speedup_vs_scalar,
/// embree_mrays_per_s,vs_embree (empty where unknown). Atomic write; throws Error.
void WriteSimdCsv(const std::string& path, const SimdTable& table);
/// The shell command that draws the table's CSV at `csv_path` as PNG and SVG with
/// tools/plot_simd.py (run from the source tree), titled with the mesh and set-up.
std::string SimdPlotCommand(const std::string& csv_path, const SimdTable& table);

}  // namespace lanes
