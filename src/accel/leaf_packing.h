#pragma once
// Packing the wide BVH's leaves: copying each leaf's triangles, in leaf order, into its SoA
// blocks (the layout of simd/wide_bvh_layout.h), from a LeafTriangles copy or straight from
// the meshes. The collapse (wide_bvh.h) decides the leaves; this step only fills them.

#include <cstdint>
#include <span>

#include "accel/bvh2.h"
#include "accel/leaf_triangles.h"
#include "geometry/analytic_shape.h"
#include "geometry/mesh_soa.h"
#include "simd/wide_bvh_layout.h"

namespace lanes {

/// One leaf of a wide BVH: primitives [first, first + count) of the leaf order, stored from
/// block `block` on: without shapes in ceil(count / kTriBlockSize) blocks; with `shapes` of
/// them analytic shapes in a ShapeLeafHeader block, the triangles' blocks, then one block
/// per shape record (LeafUnits).
struct LeafRange {
  uint32_t first, count, block;
  uint32_t shapes = 0;
};

/// Blocks a leaf of `count` primitives, `shapes` of them shapes, takes.
inline uint32_t LeafUnits(uint32_t count, uint32_t shapes) {
  const uint32_t triangle_units = (count - shapes + kTriBlockSize - 1) / kTriBlockSize;
  return shapes == 0 ? triangle_units : 1 + triangle_units + shapes;
}

/// The kernels' record of `shape` (its world-to-object map, kind and global id `prim`).
ShapeRecord MakeShapeRecord(const AnalyticShape& shape, uint32_t prim);

/// Where the leaves read their triangles: the leaf order's triangles either as a LeafTriangles
/// copy, or as `meshes` (`offsets` from MeshTriangleOffsets) read through `order` (a Bvh2's
/// prim_indices), which saves writing and reading back a leaf-ordered copy of every triangle.
class LeafSource {
 public:
  explicit LeafSource(const LeafTriangles& tris) : tris_(&tris) {}
  /// `shapes` take the global ids from offsets.back() on (after every triangle).
  LeafSource(std::span<const MeshSoA* const> meshes, std::span<const uint32_t> offsets,
             std::span<const uint32_t> order, std::span<const AnalyticShape> shapes = {})
      : meshes_(meshes), offsets_(offsets), order_(order), shapes_(shapes) {}

  /// Triangles in the leaf order.
  size_t size() const { return tris_ ? tris_->size() : order_.size(); }
  const LeafTriangles* packed() const { return tris_; }
  std::span<const MeshSoA* const> meshes() const { return meshes_; }
  std::span<const uint32_t> offsets() const { return offsets_; }
  std::span<const uint32_t> order() const { return order_; }
  std::span<const AnalyticShape> shapes() const { return shapes_; }
  /// The global id of the first shape (the triangle count).
  uint32_t first_shape() const { return offsets_.empty() ? 0 : offsets_.back(); }

 private:
  const LeafTriangles* tris_ = nullptr;
  std::span<const MeshSoA* const> meshes_;
  std::span<const uint32_t> offsets_;
  std::span<const uint32_t> order_;
  std::span<const AnalyticShape> shapes_;
};

/// The block array of `leaves` (which take blocks [1, block_count)): block 0 the never-hit
/// block empty child slots refer to, each leaf's triangles in rows of 4·ceil(count / 4)
/// lanes with never-hit lanes after them (NaN corners, kPaddingPrim ids), then
/// kSpareTriBlocks never-hit blocks. A leaf with shapes gets its header first and its shape
/// records after its triangles, the triangles and shapes each in leaf order. Parallel.
TreeVector<TriBlock> PackLeafBlocks(std::span<const LeafRange> leaves, uint32_t block_count,
                                    const LeafSource& source);

/// The box of primitives [first, first + count) of the leaf order, leaving out triangles with
/// a non-finite corner (never hit, as in the builder's bounds); an empty box (+inf, -inf) if
/// none is finite.
void LeafRangeBounds(const LeafSource& source, uint32_t first, uint32_t count, float lo[3],
                     float hi[3]);

}  // namespace lanes
