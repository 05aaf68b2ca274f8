#pragma once
// The memory layout the wide-BVH traversal kernels read: N-wide nodes stored
// structure-of-arrays over their children, and leaf triangles in SoA blocks of
// kTriBlockSize. Plain C++ so that the builder (src/accel) and the kernels (simd/) share it
// without either seeing the other's types. The idea of keeping each child coordinate in
// its own array, so that one vector load fetches one coordinate of all children, is that of
// Embree's BVHN AABB nodes and tinybvh's BVH8_CPU; the (v0, v1, v2) leaf blocks follow
// Embree's Triangle4v, the variant Embree's robust mode uses, widened to a whole leaf.

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace lanes {

/// Deepest wide tree the traversal kernels' fixed-size stacks allow (root = 0); the
/// collapse checks it.
inline constexpr int kWideMaxDepth = 64;

/// Granularity of leaf storage: a leaf's rows are a multiple of this many lanes (one 128-bit
/// vector), so a leaf of 4, 8, 12 or 16 triangles wastes at most three lanes to padding.
inline constexpr int kTriBlockSize = 4;

/// Most triangles a single leaf reference can name (a four-bit count); the collapse splits
/// bigger leaves over several children.
inline constexpr uint32_t kMaxLeafTriangles = 16;

/// A child reference: an interior node index (leaf bit clear) or a leaf (leaf bit set) whose
/// triangles fill blocks [first_block, first_block + ceil(count / kTriBlockSize)).
/// Layout of a leaf: bit 31 set, bit 30 the shape bit, bits 4..29 the first block, bits 0..3
/// count - 1. A leaf with the shape bit holds analytic shapes (and maybe triangles): its first
/// block is a ShapeLeafHeader, and count is its primitives, triangles and shapes together.
inline constexpr uint32_t kLeafBit = 0x80000000u;
inline constexpr uint32_t kShapeLeafBit = 0x40000000u;
inline constexpr uint32_t kMaxLeafBlock = (1u << 26) - 1;

/// What an unused child slot refers to: a one-triangle leaf in block 0, which the builder
/// fills with a never-hit triangle. Its box is inverted as well, so no ray gets there; if
/// flush-to-zero arithmetic ever turned that slab test into NaN, the visit is still harmless.
inline constexpr uint32_t kEmptyChild = kLeafBit;

/// Whether a child reference names a leaf (else an interior node index).
inline constexpr bool IsLeafRef(uint32_t ref) { return (ref & kLeafBit) != 0; }
/// The first storage unit of leaf `ref`.
inline constexpr uint32_t LeafFirstBlock(uint32_t ref) {
  return (ref & ~(kLeafBit | kShapeLeafBit)) >> 4;
}
/// Triangles in leaf `ref`, 1..kMaxLeafTriangles (for a leaf with shapes: its primitives).
inline constexpr uint32_t LeafTriangleCount(uint32_t ref) { return (ref & 15u) + 1; }
/// Whether leaf `ref` holds analytic shapes (its first block is a ShapeLeafHeader).
inline constexpr bool HasShapes(uint32_t ref) { return (ref & kShapeLeafBit) != 0; }
/// The reference of a leaf of `triangle_count` (1..16) triangles starting at unit
/// `first_block` (at most kMaxLeafBlock).
inline constexpr uint32_t MakeLeafRef(uint32_t first_block, uint32_t triangle_count) {
  return kLeafBit | (first_block << 4) | (triangle_count - 1);
}
/// The reference of a leaf of `primitive_count` (1..16) primitives of which some are shapes,
/// its ShapeLeafHeader at unit `first_block`.
inline constexpr uint32_t MakeShapeLeafRef(uint32_t first_block, uint32_t primitive_count) {
  return MakeLeafRef(first_block, primitive_count) | kShapeLeafBit;
}

/// One N-wide node. bounds[a][i] is child i's minimum along axis a (a = 0, 1, 2) and
/// bounds[3 + a][i] its maximum, so a ray picks the near and far planes of each axis by its
/// direction's sign once per ray, not per child. Unused slots hold kEmptyChild and the
/// inverted box (+inf, -inf), which every slab test misses. Children are packed: the used
/// slots come first (ChildCount()).
///
/// order[p] lists all N slots farthest first for a ray of direction octant p (0..3, see
/// OctantOrder()), by the children's box centres along the octant's diagonal; the opposite
/// octant 7 - p reads the same list backwards. Kernels push hit children in this order, so a
/// ray visits the nearest first without sorting by entry distance (Fuetterling, Lojewski,
/// Pfreundt, Ebert 2017, "Accelerated Single Ray Tracing for Wide Vector Units").
///
/// Cache lines: 32 N bytes (N = 4: 2 lines, N = 8: 4 lines, N = 16: 8 lines); every row
/// starts on a 16 N byte boundary, so each row is a single aligned vector load (or N / lanes
/// of them) and never straddles a line.
template <int N>
struct alignas(64) WideNode {
  static_assert(N == 4 || N == 8 || N == 16, "wide nodes have 4, 8 or 16 children");
  float bounds[6][N];
  uint32_t child[N];
  uint8_t order[4][N];
};

/// Used slots of `node`, 1..N (the first slots; the rest hold kEmptyChild).
template <int N>
inline int ChildCount(const WideNode<N>& node) {
  int n = 0;
  while (n < N && node.child[n] != kEmptyChild) ++n;
  return n;
}

/// Which of WideNode::order a ray reads, and whether backwards, from its direction's sign
/// bits (bit a set: axis a negative). Octants with z positive (0..3) read their own list;
/// the others read the opposite octant's list backwards.
struct OctantOrder {
  int list;
  bool backwards;
};
inline constexpr OctantOrder OctantOrderOf(int sign_bits) {
  return sign_bits < 4 ? OctantOrder{sign_bits, false} : OctantOrder{7 - sign_bits, true};
}
/// The same from per-axis flags, 1 where the direction is negative (PreparedRay::near_is_hi).
inline constexpr OctantOrder OctantOrderOf(const int negative[3]) {
  return OctantOrderOf(negative[0] | negative[1] << 1 | negative[2] << 2);
}
static_assert(sizeof(WideNode<4>) == 128, "BVH4 node: two cache lines");
static_assert(sizeof(WideNode<8>) == 256, "BVH8 node: four cache lines");
static_assert(sizeof(WideNode<16>) == 512, "BVH16 node: eight cache lines");

/// The storage unit of leaf triangles: room for kTriBlockSize triangles' nine coordinates
/// and primitive ids. A leaf of c triangles fills ceil(c / 4) consecutive units, read as ten
/// rows of W = 4 ceil(c / 4) lanes: row 3 corner + axis holds that coordinate of the leaf's
/// triangles, row 9 their scene-global primitive ids (uint32 bits), so a leaf of up to 16
/// triangles is one SoA block whose rows are single vector loads of 4, 8 or 16 lanes.
/// Lanes past c hold NaN corners, which every triangle test rejects, and kPaddingPrim.
/// The corners stay v0, v1, v2 (not v0 and two edges): the watertight test is only crack-free
/// when triangles that share an edge see bit-identical vertices (see leaf_triangles.h).
///
/// 160 bytes (2.5 cache lines), 32-byte aligned: W = 8 rows are aligned 256-bit loads.
struct alignas(32) TriBlock {
  float data[10 * kTriBlockSize];
};
static_assert(sizeof(TriBlock) == 160, "TriBlock: 9 coordinate rows + ids of 16 bytes");

/// Units after the last leaf's: the single-ray kernels read a leaf's rows a whole vector
/// (up to 16 lanes) at a time, so a 4-lane leaf's last coordinate row reads 8 lanes past
/// the leaf; the spare unit keeps those reads inside the array.
inline constexpr uint32_t kSpareTriBlocks = 1;

/// Lanes per row of a leaf (its triangle count rounded up to a multiple of kTriBlockSize).
inline constexpr uint32_t LeafLanes(uint32_t ref) {
  return (LeafTriangleCount(ref) + kTriBlockSize - 1) / kTriBlockSize * kTriBlockSize;
}
/// Storage units of a leaf.
inline constexpr uint32_t LeafBlocks(uint32_t ref) { return LeafLanes(ref) / kTriBlockSize; }
/// Row `row` (0..9) of leaf `ref`: 3 * corner + axis for coordinates, 9 for primitive ids.
inline const float* LeafRow(const TriBlock* blocks, uint32_t ref, int row) {
  // A row of a multi-block leaf runs on into the next blocks: index from the start of the
  // leaf's storage, not past the end of one block's array (which UBSan rightly flags).
  const float* leaf = reinterpret_cast<const float*>(blocks + LeafFirstBlock(ref));
  return leaf + size_t(row) * LeafLanes(ref);
}
/// The row of primitive ids (uint32 bits; read them with memcpy).
inline constexpr int kPrimRow = 9;

/// Primitive id of lane `k` of leaf `ref`.
inline uint32_t LeafPrim(const TriBlock* blocks, uint32_t ref, uint32_t k) {
  uint32_t prim;
  std::memcpy(&prim, LeafRow(blocks, ref, kPrimRow) + k, sizeof(prim));
  return prim;
}

/// The id of padding lanes, and of misses (the facade's kInvalidPrim).
inline constexpr uint32_t kPaddingPrim = 0xFFFFFFFFu;

/// Kinds of analytic shape (ShapeRecord::kind), each in its object space: the unit sphere at
/// the origin; the unit disk in the plane z = 0; the open tube of radius 1 about the z axis
/// from z = 0 to z = 1 (Mitsuba 3's sphere, disk and cylinder before their to_world).
inline constexpr uint32_t kShapeSphere = 0;
inline constexpr uint32_t kShapeDisk = 1;
inline constexpr uint32_t kShapeCylinder = 2;

/// One analytic shape as the kernels read it, in one storage unit: the world-to-object affine
/// map (rows of a 3x4 matrix, in double so that the object-space ray is as exact as the
/// double-precision test that follows), its kind and its scene-global primitive id.
struct ShapeRecord {
  double world_to_object[12];
  uint32_t kind;
  uint32_t prim;
};
static_assert(sizeof(ShapeRecord) <= sizeof(TriBlock), "a shape record fits one unit");

/// The first unit of a leaf with shapes: its triangles, if any, as an ordinary leaf reference
/// (the blocks right after this one), else 0, and its shape count; the shape records follow
/// the triangle blocks, one unit each.
struct ShapeLeafHeader {
  uint32_t triangles;  ///< a triangle leaf reference, or 0 for none
  uint32_t shape_count;
};
static_assert(sizeof(ShapeLeafHeader) <= sizeof(TriBlock), "a header fits one unit");

/// The header of leaf `ref` (HasShapes(ref)).
inline ShapeLeafHeader LeafHeader(const TriBlock* blocks, uint32_t ref) {
  ShapeLeafHeader h;
  std::memcpy(&h, blocks + LeafFirstBlock(ref), sizeof(h));
  return h;
}
/// Shape record `k` of leaf `ref` whose header is `h` (copied out: the units are TriBlocks).
inline ShapeRecord LeafShape(const TriBlock* blocks, uint32_t ref, const ShapeLeafHeader& h,
                             uint32_t k) {
  const uint32_t first = LeafFirstBlock(ref) + 1 + (h.triangles ? LeafBlocks(h.triangles) : 0);
  ShapeRecord s;
  std::memcpy(&s, blocks + first + k, sizeof(s));
  return s;
}

/// What a kernel needs of a wide BVH: untyped node storage of the given width (an array of
/// WideNode<width>, 64-byte aligned), the blocks, and the root reference (a node index, a
/// leaf, or kEmptyChild for an empty scene).
struct WideBvhView {
  int width = 0;
  const void* nodes = nullptr;
  const TriBlock* blocks = nullptr;
  uint32_t root = kEmptyChild;
};

}  // namespace lanes
