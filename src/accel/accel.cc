#include "accel/accel.h"

#include "accel/accel_impl.h"
#include "accel/binned_sah_builder.h"
#include "accel/bvh2.h"
#include "accel/bvh_stats.h"
#include "accel/bvh_traversal.h"
#include "accel/leaf_triangles.h"
#include "accel/primitive_bounds.h"
#include "accel/wide_bvh.h"
#include "core/error.h"
#include "core/memory_budget.h"
#include "core/timer.h"

namespace lanes {
namespace {

// Peak build memory per triangle, from what Build holds at once: primitive boxes and
// centroids (36 B), the binary tree's nodes (32 B each, up to two per triangle) and index
// (4 B), the leaf triangles (40 B; binary trees only), and during the collapse the wide nodes
// and SoA leaf blocks (padded, about 56 B). The 16-million-triangle test measures the real
// peak under this.
constexpr uint64_t kBuildBytesPerTriangle = 200;

}  // namespace

Accel Accel::Build(std::span<const MeshSoA* const> meshes) {
  return Build(meshes, AccelOptions{});
}

Accel Accel::Build(std::span<const MeshSoA* const> meshes, const AccelOptions& options) {
  return Build(meshes, {}, options);
}

Accel Accel::Build(std::span<const MeshSoA* const> meshes, std::span<const AnalyticShape> shapes,
                   const AccelOptions& options) {
  const int width = options.bvh_width;
  LANES_CHECK(width == 2 || width == 4 || width == 8 || width == 16);
  if (width == 2 && !shapes.empty()) {
    throw Error("analytic shapes need a wide BVH (width 4, 8 or 16), not the binary tree");
  }
  Timer timer;
  auto impl = std::make_unique<AccelImpl>();
  const std::vector<uint32_t> offsets = MeshTriangleOffsets(meshes);
  // Global ids are uint32_t and kInvalidPrim must stay free.
  if (uint64_t(offsets.back()) + shapes.size() >= 0xFFFFFFFFull) {
    throw Error("too many primitives for 32-bit ids");
  }
  CheckFitsInMemory(SaturatingMul(offsets.back() + uint32_t(shapes.size()), kBuildBytesPerTriangle),
                    "building the BVH over " + std::to_string(offsets.back()) + " triangles");
  CollapseOptions collapse;
  collapse.width = width;
  {
    TreeVector<BBox> boxes;
    TreeVector<Vec3> centroids;
    ComputePrimitiveBounds(meshes, offsets, &boxes, &centroids);
    AppendShapeBounds(shapes, &boxes, &centroids);
    BinnedSahConfig config;
    // The collapse merges every subtree this small into one leaf, so building it is wasted.
    if (width > 2) config.leaf_threshold = collapse.merge_leaf_triangles;
    impl->bvh = BuildBinnedSah(boxes, centroids, config);
  }
  BvhStats& stats = impl->stats;
  if (width == 2) {
    impl->tris = PackLeafTriangles(meshes, offsets, impl->bvh.prim_indices);
    impl->bvh.prim_indices = {};
    FillBvh2Stats(impl->bvh, &stats);
    stats.bvh_bytes += impl->tris.Bytes();
  } else {
    // The leaf blocks are filled from the meshes directly: a leaf-ordered copy in between
    // would be written and read once, for nothing.
    impl->wide = CollapseBvh(impl->bvh, meshes, offsets, collapse, shapes);
    impl->bvh = {};
    FillWideBvhStats(impl->wide, &stats);
  }
  stats.triangles = offsets.back();
  stats.shapes = shapes.size();
  stats.build_ms = timer.Milliseconds();
  return Accel(std::move(impl));
}

Accel::Accel(std::unique_ptr<AccelImpl> impl) : impl_(std::move(impl)) {}
Accel::Accel(Accel&&) noexcept = default;
Accel& Accel::operator=(Accel&&) noexcept = default;
Accel::~Accel() = default;

const BvhStats& Accel::stats() const { return impl_->stats; }

}  // namespace lanes
