#pragma once
// The inputs the benchmarks share, made lazily and cached for the mesh being measured: the
// mesh itself, its three ray sets (compacted for timing), brute-force references, lanes trees
// per width and the Embree scene and figures. Benchmarks run mesh by mesh in registration
// order, so only the current mesh's inputs are kept (a 4M-triangle mesh and its trees are
// large).

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bench/embree_baseline.h"
#include "harness/bench_timer.h"
#include "harness/kernel_checks.h"
#include "harness/trace_work.h"

namespace lanes::bench {

/// A benchmark mesh: generated (triangles > 0) or an OBJ file.
struct MeshSpec {
  std::string name;        ///< in benchmark names: "blob-1M", "dragon"
  uint64_t triangles = 0;  ///< for generated meshes: the target count
  std::string path;        ///< for files
};

/// The source tree (the folder holding bench/ and scenes/).
std::string SourceDir();
/// ../shared next to the source tree (or $LANES_SHARED_DIR); empty when it is not there.
std::string SharedDir();
/// Generated 10k, 100k, 1M and 4M blobs, then the shared meshes that are present.
std::vector<MeshSpec> BenchMeshes();

/// Settings main() may change from the command line before benchmarks run.
struct BenchSettings {
  int width = 512, height = 512;  ///< rays per kind: one per pixel
  TimingOptions baseline_timing;  ///< for figures measured once outside a benchmark loop
};
BenchSettings& Settings();

/// The cached inputs of one mesh.
class MeshInputs {
 public:
  explicit MeshInputs(const MeshSpec& spec) : spec_(spec) {}
  const MeshSpec& spec() const { return spec_; }
  const MeshSoA& mesh();
  /// A lanes tree of `bvh_width` (the last one asked for is kept).
  const Accel& accel(int bvh_width);
  const TraceWork& work(RayKind kind);
  const ReferenceSubset& reference(RayKind kind);
#if defined(LANES_HAVE_EMBREE)
  /// The Embree scene, committed once on a device with all threads.
  const EmbreeScene& embree();
  /// Embree's Mrays/s for (kind, packet width): checked against brute force, then timed with
  /// TimePasses once; a benchmark that measured it already may Record() its own figure.
  double EmbreeMrays(RayKind kind, int packet);
  void RecordEmbreeMrays(RayKind kind, int packet, double mrays) { embree_mrays_[{int(kind), packet}] = mrays; }
#endif

 private:
  void MakeRays();

  MeshSpec spec_;
  std::optional<MeshSoA> mesh_;
  int accel_width_ = 0;
  std::optional<Accel> accel_;
  bool have_rays_ = false;
  TraceWork work_[3];
  ReferenceSubset reference_[3];
#if defined(LANES_HAVE_EMBREE)
  std::unique_ptr<EmbreeDevice> embree_device_;
  std::unique_ptr<EmbreeScene> embree_scene_;
  std::map<std::pair<int, int>, double> embree_mrays_;
#endif
};

/// The inputs of `spec`, dropping those of any other mesh.
MeshInputs& InputsFor(const MeshSpec& spec);

/// Median of per-iteration seconds (0 for none).
double Median(std::vector<double> seconds);

}  // namespace lanes::bench
