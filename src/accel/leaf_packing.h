#pragma once
// Packing the wide BVH's leaves: copying each leaf's triangles, in leaf order, into its SoA
// blocks (the layout of simd/wide_bvh_layout.h), from a LeafTriangles copy or straight from
// the meshes. The collapse (wide_bvh.h) decides the leaves; this step only fills them.

#include <cstdint>
#include <span>

#include "accel/bvh2.h"
#include "accel/leaf_triangles.h"
#include "geometry/mesh_soa.h"
#include "simd/wide_bvh_layout.h"

namespace lanes {

/// One leaf of a wide BVH: triangles [first, first + count) of the leaf order, stored from
/// block `block` on in ceil(count / kTriBlockSize) blocks.
struct LeafRange {
  uint32_t first, count, block;
};

/// Where the leaves read their triangles: the leaf order's triangles either as a LeafTriangles
/// copy, or as `meshes` (`offsets` from MeshTriangleOffsets) read through `order` (a Bvh2's
/// prim_indices), which saves writing and reading back a leaf-ordered copy of every triangle.
class LeafSource {
 public:
  explicit LeafSource(const LeafTriangles& tris) : tris_(&tris) {}
  LeafSource(std::span<const MeshSoA* const> meshes, std::span<const uint32_t> offsets,
             std::span<const uint32_t> order)
      : meshes_(meshes), offsets_(offsets), order_(order) {}

  /// Triangles in the leaf order.
  size_t size() const { return tris_ ? tris_->size() : order_.size(); }
  const LeafTriangles* packed() const { return tris_; }
  std::span<const MeshSoA* const> meshes() const { return meshes_; }
  std::span<const uint32_t> offsets() const { return offsets_; }
  std::span<const uint32_t> order() const { return order_; }

 private:
  const LeafTriangles* tris_ = nullptr;
  std::span<const MeshSoA* const> meshes_;
  std::span<const uint32_t> offsets_;
  std::span<const uint32_t> order_;
};

/// The block array of `leaves` (which take blocks [1, block_count)): block 0 the never-hit
/// block empty child slots refer to, each leaf's triangles in rows of 4·ceil(count / 4)
/// lanes with never-hit lanes after them (NaN corners, kPaddingPrim ids), then
/// kSpareTriBlocks never-hit blocks. Parallel.
TreeVector<TriBlock> PackLeafBlocks(std::span<const LeafRange> leaves, uint32_t block_count,
                                    const LeafSource& source);

/// The box of triangles [first, first + count) of the leaf order, leaving out triangles with
/// a non-finite corner (never hit, as in the builder's bounds); an empty box (+inf, -inf) if
/// none is finite.
void LeafRangeBounds(const LeafSource& source, uint32_t first, uint32_t count, float lo[3],
                     float hi[3]);

}  // namespace lanes
