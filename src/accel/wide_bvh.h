#pragma once
// Collapsing the binary tree into N-wide nodes (N = 4, 8, 16), in the layout
// simd/wide_bvh_layout.h defines for the kernels. Three steps: the collapse proper
// (CollapseNodes: the cut, the nodes, which triangles each leaf holds), packing the leaves'
// triangle blocks (leaf_packing.h), and the tree's figures (bvh_stats.h); CollapseBvh runs
// all three.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

#include "accel/accel.h"
#include "accel/bvh2.h"
#include "accel/leaf_packing.h"
#include "accel/leaf_triangles.h"
#include "geometry/analytic_shape.h"
#include "geometry/mesh_soa.h"
#include "simd/wide_bvh_layout.h"

namespace lanes {

/// Knobs of the collapse. The defaults are the ones the facade uses.
struct CollapseOptions {
  /// Children per node: 4, 8 or 16.
  int width = 8;
  /// A binary subtree of at most this many triangles becomes one wide leaf. The binary
  /// builder's SAH (traversal and intersection cost 1) splits down to under two triangles
  /// per leaf, but a wide leaf tests up to 16 triangles in one or a few vector steps, and
  /// every level saved is a cache miss saved on large meshes: on the 1M-triangle test mesh
  /// 16 traced faster than smaller merges on every ray kind and kernel, and larger ones
  /// (with a wider count field) slower again. At most kMaxLeafTriangles.
  uint32_t merge_leaf_triangles = kMaxLeafTriangles;
  /// Subtrees of more triangles than this search their cut as parallel tasks (the tree is
  /// the same whatever this is).
  uint32_t parallel_cut_triangles = 32 * 1024;
  /// Global ids from this one on are analytic shapes (CollapseBvh sets it from the meshes'
  /// triangle count when there are shapes); leaves holding any become shape leaves.
  uint32_t first_shape = 0xFFFFFFFFu;
};

/// One 64-byte unit of node storage (what keeps the node array line-aligned).
struct alignas(64) NodeLine {
  unsigned char bytes[64];
};

/// An N-wide BVH with leaf-ordered triangle blocks.
struct WideBvh {
  int width = 0;
  TreeVector<NodeLine> node_storage;  ///< WideNode<width>[node_count]
  size_t node_count = 0;
  /// Block 0 is the never-hit block empty child slots refer to; leaves follow in the
  /// order the collapse meets them, then kSpareTriBlocks never-hit blocks.
  TreeVector<TriBlock> blocks;
  uint32_t root = kEmptyChild;  ///< node 0, a leaf (tiny scenes), or kEmptyChild (empty ones)

  // The figures, from MeasureWideBvh.
  uint64_t leaf_count = 0;
  uint64_t leaf_triangles = 0;  ///< triangles over all leaves (each triangle is in one)
  int max_depth = 0;            ///< depth of the deepest leaf, root = 0
  double sah_cost = 0;          ///< as BvhStats::sah_cost, with a wide node costing 1

  size_t NodeBytes() const { return size_t(width) * 32; }
  /// Node and block storage.
  size_t Bytes() const {
    return node_storage.size() * sizeof(NodeLine) + blocks.size() * sizeof(TriBlock);
  }
  WideBvhView View() const { return {width, node_storage.data(), blocks.data(), root}; }
  template <int N>
  const WideNode<N>* Nodes() const {
    return reinterpret_cast<const WideNode<N>*>(node_storage.data());
  }
};

/// The box of triangles [first, first + count) of the leaf order into lo and hi: how the
/// collapse bounds the parts of a leaf too big for one reference.
using RangeBoundsFn = std::function<void(uint32_t first, uint32_t count, float lo[3], float hi[3])>;

/// What the collapse proper makes: the wide nodes, their octant orders and leaf references
/// (bvh.blocks empty, the figures unset), and the leaves those references name, in the
/// order the collapse placed them (their blocks ascending).
struct CollapsedTree {
  WideBvh bvh;
  TreeVector<LeafRange> leaves;
  uint32_t block_count = 1;  ///< blocks the leaves take, the never-hit block 0 included
};

/// Collapses `bvh` into options.width-wide nodes: of the ways to open binary nodes into
/// the wide node above them (at most N children each), the one whose wide nodes have the
/// least summed surface area, found by dynamic programming (Ylitie, Karras, Laine 2017).
/// Each binary subtree of at most options.merge_leaf_triangles triangles becomes one leaf;
/// a leaf of more than kMaxLeafTriangles becomes a node over equal parts, boxed with
/// range_bounds. Throws Error if the leaves need more blocks than a leaf reference can name.
CollapsedTree CollapseNodes(const Bvh2& bvh, const CollapseOptions& options,
                            const RangeBoundsFn& range_bounds);

/// The whole wide BVH of `bvh` (whose leaves index `tris`, in leaf order): CollapseNodes,
/// the leaves' blocks packed from `tris` (PackLeafBlocks), and the figures (MeasureWideBvh).
/// Leaves become blocks of kTriBlockSize triangles padded with never-hit triangles. Throws
/// Error if the tree is deeper than the kernels' stacks allow or has more blocks than a leaf
/// reference can name.
WideBvh CollapseBvh(const Bvh2& bvh, const LeafTriangles& tris, const CollapseOptions& options);

/// The same collapse reading the triangles straight from `meshes` (`offsets` from
/// MeshTriangleOffsets) in the order bvh.prim_indices lists them, so no LeafTriangles copy is
/// made; the result is identical to packing them first. `shapes` are the primitives after
/// the triangles (global ids offsets.back() on), packed into their leaves' shape records.
WideBvh CollapseBvh(const Bvh2& bvh, std::span<const MeshSoA* const> meshes,
                    std::span<const uint32_t> offsets, const CollapseOptions& options,
                    std::span<const AnalyticShape> shapes = {});

}  // namespace lanes
