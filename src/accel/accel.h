#pragma once
// The acceleration-structure facade: build once over the scene's meshes, then answer
// closest-hit and any-hit queries on ray batches. Its internals (tree layout, kernels) can
// change without touching the renderer.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/ray_batch.h"
#include "geometry/mesh_soa.h"

namespace lanes {

/// Figures about a built tree, for the statistics the command line prints.
struct BvhStats {
  uint64_t triangles = 0;
  uint64_t interior_nodes = 0;
  uint64_t leaf_nodes = 0;
  double avg_tris_per_leaf = 0;
  uint64_t bytes_per_node = 0;
  uint64_t bvh_bytes = 0;     ///< nodes plus leaf triangle storage
  double sah_cost = 0;        ///< SAH cost (traversal cost 1, intersection cost 1) over the root area
  int max_depth = 0;
  int bvh_width = 2;
  double build_ms = 0;
};

/// What the single-ray kernel's walks of a wide tree visited, summed over rays: the work a
/// tree asks of single-ray traversal, counted, not timed.
struct WalkCounts {
  uint64_t rays = 0;       ///< valid rays walked
  uint64_t nodes = 0;      ///< interior nodes whose child boxes were tested
  uint64_t leaves = 0;     ///< leaves whose triangles were tested
  uint64_t triangles = 0;  ///< triangles tested (padding lanes not counted)

  WalkCounts& operator+=(const WalkCounts& o) {
    rays += o.rays;
    nodes += o.nodes;
    leaves += o.leaves;
    triangles += o.triangles;
    return *this;
  }
};

class AccelImpl;

/// How rays are traced. kAuto picks what measures fastest for the query.
enum class TraceKernel { kAuto, kSingle, kPacket4, kPacket8, kPacket16, kHybrid };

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
};

/// Build-time choices.
struct AccelOptions {
  /// Children per node: 2 (the binary tree, scalar traversal only) or 4, 8, 16 (collapsed
  /// wide nodes, SIMD kernels). 16 by measurement: on the 871k-triangle dragon it traced
  /// every ray kind at least as fast as 8 (and 4) with every kernel, on AVX-512, AVX2 and
  /// SSE4 alike, and rendered the dragon scene as fast.
  int bvh_width = 16;
};

/// "single", "packet4", ... "hybrid", "auto"; false for an unknown name.
bool ParseTraceKernel(const std::string& name, TraceKernel* out);
const char* TraceKernelName(TraceKernel kernel);

/// A BVH over triangles. Global primitive index = the mesh's triangle offset (meshes in the
/// order given) + the triangle's index within its mesh.
class Accel {
 public:
  /// Builds in parallel in the current oneTBB arena; the tree does not depend on the thread count.
  static Accel Build(std::span<const MeshSoA* const> meshes);
  static Accel Build(std::span<const MeshSoA* const> meshes, const AccelOptions& options);

  Accel(Accel&&) noexcept;
  Accel& operator=(Accel&&) noexcept;
  ~Accel();

  /// Closest hit for every valid ray (tfar >= tnear), misses get prim = kInvalidPrim, t = inf.
  /// The automatic kernel, with the batch's RayBatch::coherent_run as the only option (the
  /// integrators' camera batches still state their order there).
  void Intersect(const RayBatch& rays, HitBatch* hits) const;
  /// Any hit within [tnear, tfar]: occluded[i] = 1 if ray i hits something, else 0.
  void Occluded(const RayBatch& rays, std::vector<uint8_t>* occluded) const;
  /// The same queries through a chosen kernel and options (all give the same answers).
  void Intersect(const RayBatch& rays, HitBatch* hits, TraceKernel kernel,
                 const TraceOptions& options = {}) const;
  void Occluded(const RayBatch& rays, std::vector<uint8_t>* occluded, TraceKernel kernel,
                const TraceOptions& options = {}) const;

  const BvhStats& stats() const;

  /// What the single-ray kernel's walks visit for these rays (closest hit, or any hit),
  /// counted through the kernel's statistics hooks. Wide trees only: throws Error for the
  /// binary one.
  WalkCounts CountWalks(const RayBatch& rays, bool any_hit) const;

 private:
  explicit Accel(std::unique_ptr<AccelImpl> impl);
  std::unique_ptr<AccelImpl> impl_;
};

}  // namespace lanes
