#pragma once
// The SIMD width comparison: every available target traces every ray kind with every kernel
// over one tree, checked against brute force, then timed; printed as a table and saved as CSV.

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "geometry/mesh_soa.h"
#include "harness/bench_timer.h"
#include "harness/kernel_checks.h"
#include "harness/trace_work.h"

namespace lanes {

/// What a sweep measures and how long it times each configuration.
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

/// A whole sweep: its set-up and a row per measurement.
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
