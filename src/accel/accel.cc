#include "accel/accel.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include "accel/accel_impl.h"
#include "accel/binned_sah_builder.h"
#include "accel/bvh2.h"
#include "accel/bvh_stats.h"
#include "accel/bvh_traversal.h"
#include "accel/leaf_triangles.h"
#include "accel/wide_bvh.h"
#include "core/error.h"
#include "core/timer.h"

namespace lanes {

namespace {

// Per-triangle bounds and centroids for the builder, one parallel loop per mesh.
void ComputePrimitiveBounds(std::span<const MeshSoA* const> meshes,
                            std::span<const uint32_t> offsets, TreeVector<BBox>* boxes,
                            TreeVector<Vec3>* centroids) {
  boxes->resize(offsets.back());
  centroids->resize(offsets.back());
  for (size_t k = 0; k < meshes.size(); ++k) {
    const MeshSoA& mesh = *meshes[k];
    const uint32_t vertex_count = uint32_t(mesh.VertexCount());
    BBox* box_out = boxes->data() + offsets[k];
    Vec3* centroid_out = centroids->data() + offsets[k];
    tbb::parallel_for(tbb::blocked_range<size_t>(0, mesh.TriangleCount(), 8 * 1024),
                      [&](const tbb::blocked_range<size_t>& r) {
                        for (size_t i = r.begin(); i < r.end(); ++i) {
                          const uint32_t ia = mesh.i0[i], ib = mesh.i1[i], ic = mesh.i2[i];
                          LANES_CHECK(ia < vertex_count && ib < vertex_count && ic < vertex_count);
                          const Vec3 a = mesh.Position(ia), b = mesh.Position(ib),
                                     c = mesh.Position(ic);
                          BBox box;
                          Vec3 centroid(0.0f);
                          // A triangle with a non-finite corner can never be hit (the triangle test
                          // turns it into NaN); an empty box keeps it from poisoning the bounds of
                          // its node.
                          if (IsFinite(a) && IsFinite(b) && IsFinite(c)) {
                            box.Extend(a);
                            box.Extend(b);
                            box.Extend(c);
                            // Scaled before summing so corners near FLT_MAX do not overflow.
                            constexpr float kThird = 1.0f / 3.0f;
                            centroid = a * kThird + b * kThird + c * kThird;
                          }
                          box_out[i] = box;
                          centroid_out[i] = centroid;
                        }
                      });
  }
}

}  // namespace

Accel Accel::Build(std::span<const MeshSoA* const> meshes) {
  return Build(meshes, AccelOptions{});
}

Accel Accel::Build(std::span<const MeshSoA* const> meshes, const AccelOptions& options) {
  const int width = options.bvh_width;
  LANES_CHECK(width == 2 || width == 4 || width == 8 || width == 16);
  Timer timer;
  auto impl = std::make_unique<AccelImpl>();
  const std::vector<uint32_t> offsets = MeshTriangleOffsets(meshes);
  {
    TreeVector<BBox> boxes;
    TreeVector<Vec3> centroids;
    ComputePrimitiveBounds(meshes, offsets, &boxes, &centroids);
    impl->bvh = BuildBinnedSah(boxes, centroids);
  }
  impl->tris = PackLeafTriangles(meshes, offsets, impl->bvh.prim_indices);
  impl->bvh.prim_indices = {};

  BvhStats& stats = impl->stats;
  if (width == 2) {
    FillBvh2Stats(impl->bvh, &stats);
    stats.bvh_bytes += impl->tris.Bytes();
  } else {
    CollapseOptions collapse;
    collapse.width = width;
    impl->wide = CollapseBvh(impl->bvh, impl->tris, collapse);
    impl->bvh = {};
    impl->tris = {};
    FillWideBvhStats(impl->wide, &stats);
  }
  stats.triangles = offsets.back();
  stats.build_ms = timer.Milliseconds();
  return Accel(std::move(impl));
}

Accel::Accel(std::unique_ptr<AccelImpl> impl) : impl_(std::move(impl)) {}
Accel::Accel(Accel&&) noexcept = default;
Accel& Accel::operator=(Accel&&) noexcept = default;
Accel::~Accel() = default;

void Accel::Intersect(const RayBatch& rays, HitBatch* hits) const {
  Intersect(rays, hits, TraceKernel::kAuto);
}

void Accel::Occluded(const RayBatch& rays, std::vector<uint8_t>* occluded) const {
  Occluded(rays, occluded, TraceKernel::kAuto);
}

const BvhStats& Accel::stats() const { return impl_->stats; }

}  // namespace lanes
