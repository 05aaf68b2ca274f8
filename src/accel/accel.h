#pragma once
// The acceleration-structure facade: build once over the scene's meshes, then answer
// closest-hit and any-hit queries on ray batches. Its internals (tree layout, kernels) can
// change without touching the renderer.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "accel/trace_options.h"
#include "core/bbox.h"
#include "core/transform.h"
#include "core/ray_batch.h"
#include "geometry/analytic_shape.h"
#include "geometry/mesh_soa.h"

namespace lanes {

/// Figures about a built tree, for the statistics the command line prints.
struct BvhStats {
  uint64_t triangles = 0;
  uint64_t shapes = 0;  ///< analytic shapes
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
  uint64_t triangles = 0;  ///< triangles tested (padding lanes not counted; shapes count too)

  WalkCounts& operator+=(const WalkCounts& o) {
    rays += o.rays;
    nodes += o.nodes;
    leaves += o.leaves;
    triangles += o.triangles;
    return *this;
  }
};

class AccelImpl;

/// One placement of an instanced group (Mitsuba's instance of a shapegroup): the group's
/// index in the groups SetInstances() takes, its to_world (affine and invertible), and the
/// global id its group's primitive 0 gets (the group's prim p hits as prim_base + p).
struct AccelInstance {
  uint32_t group = 0;
  Transform to_world;
  uint32_t prim_base = 0;
};

/// How rays are traced. kAuto picks what measures fastest for the query.
enum class TraceKernel { kAuto, kSingle, kPacket4, kPacket8, kPacket16, kHybrid };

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

/// A BVH over triangles and analytic shapes. Global primitive index of a triangle = the
/// mesh's triangle offset (meshes in the order given) + the triangle's index within its mesh;
/// of shape k = the triangle count + k; of an instanced group's prim p = its instance's
/// AccelInstance::prim_base + p (SetInstances). A closest hit on a shape stores in (u, v) the
/// hit parameters AnalyticShape::SurfaceAt takes.
class Accel {
 public:
  /// Builds in parallel in the current oneTBB arena; the tree does not depend on the thread count.
  static Accel Build(std::span<const MeshSoA* const> meshes);
  static Accel Build(std::span<const MeshSoA* const> meshes, const AccelOptions& options);
  /// The same over triangles and `shapes` in one tree (leaves may hold both). Shapes need a
  /// wide tree: width 2 with shapes throws Error.
  static Accel Build(std::span<const MeshSoA* const> meshes, std::span<const AnalyticShape> shapes,
                     const AccelOptions& options = {});

  Accel(Accel&&) noexcept;
  Accel& operator=(Accel&&) noexcept;
  ~Accel();

  /// Closest hit for every valid ray (tfar >= tnear), misses get prim = kInvalidPrim, t = inf,
  /// through the automatic kernel.
  void Intersect(const RayBatch& rays, HitBatch* hits, const TraceOptions& options = {}) const;
  /// Any hit within [tnear, tfar]: occluded[i] = 1 if ray i hits something, else 0.
  void Occluded(const RayBatch& rays, std::vector<uint8_t>* occluded, const TraceOptions& options = {}) const;
  /// The same queries through a chosen kernel and options (all give the same answers).
  void Intersect(const RayBatch& rays, HitBatch* hits, TraceKernel kernel,
                 const TraceOptions& options = {}) const;
  void Occluded(const RayBatch& rays, std::vector<uint8_t>* occluded, TraceKernel kernel,
                const TraceOptions& options = {}) const;

  const BvhStats& stats() const;

  /// Adds a top level of instances (a two-level BVH): every query then also traces, after
  /// this tree, each ray against the instances whose world box it enters, transformed into
  /// the group's space (origin by the inverse to_world, direction by its linear part, not
  /// renormalised, so t is the same distance in both spaces), and keeps the closer hit.
  /// groups[g] is traced for every instance of g (one copy of its geometry), group_bounds[g]
  /// is its object-space box; the groups must have no instances themselves. Replaces
  /// earlier instances.
  void SetInstances(std::vector<Accel> groups, std::span<const BBox> group_bounds,
                    std::vector<AccelInstance> instances);

  /// What the single-ray kernel's walks visit for these rays (closest hit, or any hit),
  /// counted through the kernel's statistics hooks. Wide trees only: throws Error for the
  /// binary one.
  WalkCounts CountWalks(const RayBatch& rays, bool any_hit) const;

 private:
  explicit Accel(std::unique_ptr<AccelImpl> impl);
  std::unique_ptr<AccelImpl> impl_;
};

}  // namespace lanes
