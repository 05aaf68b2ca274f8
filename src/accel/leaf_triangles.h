#pragma once
// Triangles repacked in the BVH's leaf order, one array per coordinate, so a leaf's
// triangles are contiguous and traversal reads them without an index lookup.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "accel/bvh2.h"
#include "geometry/mesh_soa.h"

namespace lanes {

/// Leaf-ordered triangle corners plus each triangle's scene-global index. The corners are
/// kept as v0, v1, v2 rather than v0, e1 = v1 - v0, e2 = v2 - v0: the watertight test (Woop,
/// Benthin, Wald 2013) is only crack-free when triangles sharing an edge see bit-identical
/// vertices, and v0 + (v1 - v0) rounds differently from the v1 the neighbour stores.
struct LeafTriangles {
  TreeVector<float> v0x, v0y, v0z;
  TreeVector<float> v1x, v1y, v1z;
  TreeVector<float> v2x, v2y, v2z;
  TreeVector<uint32_t> prim;  ///< global primitive index (mesh offset + local index)

  size_t size() const { return prim.size(); }
  /// Bytes of triangle storage (for BvhStats::bvh_bytes).
  size_t Bytes() const { return size() * (9 * sizeof(float) + sizeof(uint32_t)); }
  /// Resizes every array; new elements are left uninitialised.
  void Resize(size_t n);
};

/// Global triangle offsets of meshes in order: result[k] is the first global index of mesh k,
/// result[meshes.size()] the total triangle count.
std::vector<uint32_t> MeshTriangleOffsets(std::span<const MeshSoA* const> meshes);

/// Packs the triangles of `meshes` in the order `leaf_order` lists their global indices
/// (a Bvh2's prim_indices). `offsets` comes from MeshTriangleOffsets. Parallel.
LeafTriangles PackLeafTriangles(std::span<const MeshSoA* const> meshes,
                                std::span<const uint32_t> offsets,
                                std::span<const uint32_t> leaf_order);

}  // namespace lanes
