#include "accel/leaf_packing.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "core/error.h"

namespace lanes {
namespace {

constexpr uint32_t kNaNBits = 0x7FC00000u;

// A leaf span of `blocks` units with rows of 4 * blocks lanes: NaN corners, padding ids.
void FillNeverHit(TriBlock* first, uint32_t blocks) {
  const uint32_t width = blocks * kTriBlockSize;
  float* data = first->data;
  for (uint32_t k = 0; k < 10 * width; ++k) {
    const uint32_t bits = k < uint32_t(kPrimRow) * width ? kNaNBits : kPaddingPrim;
    std::memcpy(data + k, &bits, sizeof(bits));
  }
}

// Triangle j of the leaf order from a LeafTriangles copy: its nine corner coordinates (v0,
// v1, v2, each x y z) and its global id.
class PackedCorners {
 public:
  explicit PackedCorners(const LeafTriangles& tris) : tris_(tris) {}
  void Get(uint32_t j, float corner[9], uint32_t* prim) const {
    const float c[9] = {tris_.v0x[j], tris_.v0y[j], tris_.v0z[j], tris_.v1x[j], tris_.v1y[j],
                        tris_.v1z[j], tris_.v2x[j], tris_.v2y[j], tris_.v2z[j]};
    std::memcpy(corner, c, sizeof(c));
    *prim = tris_.prim[j];
  }
  // No shapes in a LeafTriangles copy.
  bool IsShape(uint32_t) const { return false; }
  const AnalyticShape& Shape(uint32_t) const { std::abort(); }
  uint32_t Prim(uint32_t j) const { return tris_.prim[j]; }
  // Already sequential in leaf order: nothing to fetch ahead.
  void PrefetchIndices(uint32_t) const {}
  void PrefetchCorners(uint32_t) const {}

 private:
  const LeafTriangles& tris_;
};

// The same from the meshes themselves, through the tree's primitive order.
class MeshCorners {
 public:
  explicit MeshCorners(const LeafSource& source)
      : meshes_(source.meshes()),
        offsets_(source.offsets()),
        order_(source.order()),
        shapes_(source.shapes()),
        first_shape_(source.first_shape()) {}
  /// Whether primitive j of the leaf order is a shape (else a triangle, for Get).
  bool IsShape(uint32_t j) const { return order_[j] >= first_shape_; }
  const AnalyticShape& Shape(uint32_t j) const { return shapes_[order_[j] - first_shape_]; }
  uint32_t Prim(uint32_t j) const { return order_[j]; }
  void Get(uint32_t j, float corner[9], uint32_t* prim) const {
    const uint32_t global = order_[j];
    const size_t k = MeshOf(global);
    const MeshSoA& mesh = *meshes_[k];
    const uint32_t local = global - offsets_[k];
    const uint32_t v[3] = {mesh.i0[local], mesh.i1[local], mesh.i2[local]};
    for (int c = 0; c < 3; ++c) {
      corner[3 * c + 0] = mesh.px[v[c]];
      corner[3 * c + 1] = mesh.py[v[c]];
      corner[3 * c + 2] = mesh.pz[v[c]];
    }
    *prim = global;
  }
  // Fetching ahead for Get(j): first the corner indices, later (once those have arrived)
  // the corners themselves.
  void PrefetchIndices(uint32_t j) const {
    const uint32_t global = order_[j];
    if (global >= first_shape_) return;
    const size_t k = MeshOf(global);
    const uint32_t local = global - offsets_[k];
    const MeshSoA& mesh = *meshes_[k];
    __builtin_prefetch(&mesh.i0[local]);
    __builtin_prefetch(&mesh.i1[local]);
    __builtin_prefetch(&mesh.i2[local]);
  }
  void PrefetchCorners(uint32_t j) const {
    const uint32_t global = order_[j];
    if (global >= first_shape_) return;
    const size_t k = MeshOf(global);
    const uint32_t local = global - offsets_[k];
    const MeshSoA& mesh = *meshes_[k];
    for (const uint32_t v : {mesh.i0[local], mesh.i1[local], mesh.i2[local]}) {
      __builtin_prefetch(&mesh.px[v]);
      __builtin_prefetch(&mesh.py[v]);
      __builtin_prefetch(&mesh.pz[v]);
    }
  }

 private:
  // The mesh whose range holds `global`: the last offset <= global (upper_bound skips the
  // empty meshes that share an offset with the next one).
  size_t MeshOf(uint32_t global) const {
    if (meshes_.size() == 1) return 0;
    return size_t(std::upper_bound(offsets_.begin(), offsets_.end(), global) - offsets_.begin()) -
           1;
  }

  std::span<const MeshSoA* const> meshes_;
  std::span<const uint32_t> offsets_;
  std::span<const uint32_t> order_;
  std::span<const AnalyticShape> shapes_;
  uint32_t first_shape_;
};

// The triangles of the leaf order's [first, first + count) that `take` accepts (all, or all
// but the shapes), in order, into the leaf rows from `block` on: ceil(n / 4) blocks.
template <typename Corners, typename Take>
void PackTriangles(const Corners& tris, uint32_t first, uint32_t count, uint32_t n, Take take,
                   TriBlock* block) {
  const uint32_t units = (n + kTriBlockSize - 1) / kTriBlockSize;
  const uint32_t width = units * kTriBlockSize;
  FillNeverHit(block, units);
  float* rows = block->data;
  uint32_t lane = 0;
  for (uint32_t j = first; j < first + count; ++j) {
    if (!take(j)) continue;
    float corner[9];
    uint32_t prim;
    tris.Get(j, corner, &prim);
    for (int r = 0; r < 9; ++r) rows[r * width + lane] = corner[r];
    std::memcpy(rows + kPrimRow * width + lane, &prim, sizeof(prim));
    ++lane;
  }
}

// A leaf with shapes: its header, its triangles (if any) as a triangle leaf in the blocks
// after the header, then one record per shape.
template <typename Corners>
void PackShapeLeaf(const LeafRange& leaf, const Corners& prims, TreeVector<TriBlock>* blocks) {
  const uint32_t triangles = leaf.count - leaf.shapes;
  ShapeLeafHeader header{triangles ? MakeLeafRef(leaf.block + 1, triangles) : 0u, leaf.shapes};
  TriBlock* out = blocks->data() + leaf.block;
  std::memset(out, 0, sizeof(TriBlock));
  std::memcpy(out, &header, sizeof(header));
  if (triangles) {
    PackTriangles(prims, leaf.first, leaf.count, triangles,
                  [&](uint32_t j) { return !prims.IsShape(j); }, out + 1);
  }
  TriBlock* record = out + 1 + (triangles ? LeafBlocks(header.triangles) : 0);
  for (uint32_t j = leaf.first; j < leaf.first + leaf.count; ++j) {
    if (!prims.IsShape(j)) continue;
    const ShapeRecord r = MakeShapeRecord(prims.Shape(j), prims.Prim(j));
    std::memset(record, 0, sizeof(TriBlock));
    std::memcpy(record, &r, sizeof(r));
    ++record;
  }
}

template <typename Corners>
void PackLeaves(std::span<const LeafRange> leaves, const Corners& tris, TreeVector<TriBlock>* blocks) {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size(), 1024),
                    [&](const tbb::blocked_range<size_t>& range) {
                      for (size_t i = range.begin(); i < range.end(); ++i) {
                        // Two leaves ahead the triangles' corner indices are fetched, one
                        // leaf ahead their vertices: a leaf's gathers otherwise wait on one
                        // cache miss after another.
                        if (i + 2 < range.end()) {
                          const LeafRange& next = leaves[i + 2];
                          for (uint32_t j = 0; j < next.count; ++j) tris.PrefetchIndices(next.first + j);
                        }
                        if (i + 1 < range.end()) {
                          const LeafRange& next = leaves[i + 1];
                          for (uint32_t j = 0; j < next.count; ++j) tris.PrefetchCorners(next.first + j);
                        }
                        const LeafRange& leaf = leaves[i];
                        if (leaf.shapes != 0) {
                          PackShapeLeaf(leaf, tris, blocks);
                        } else {
                          PackTriangles(tris, leaf.first, leaf.count, leaf.count,
                                        [](uint32_t) { return true; }, blocks->data() + leaf.block);
                        }
                      }
                    });
}

template <typename Corners>
void RangeBounds(const Corners& tris, uint32_t first, uint32_t count, float lo[3], float hi[3]) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (int a = 0; a < 3; ++a) {
    lo[a] = kInf;
    hi[a] = -kInf;
  }
  for (uint32_t t = first; t < first + count; ++t) {
    if (tris.IsShape(t)) {
      const BBox box = tris.Shape(t).Bounds();
      const float blo[3] = {box.min.x, box.min.y, box.min.z}, bhi[3] = {box.max.x, box.max.y, box.max.z};
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], blo[a]);
        hi[a] = std::max(hi[a], bhi[a]);
      }
      continue;
    }
    float p[3][3];
    uint32_t prim;
    tris.Get(t, &p[0][0], &prim);
    bool finite = true;
    for (const auto& c : p)
      for (float x : c) finite = finite && std::isfinite(x);
    if (!finite) continue;
    for (const auto& c : p)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], c[a]);
        hi[a] = std::max(hi[a], c[a]);
      }
  }
}

}  // namespace

static_assert(uint32_t(ShapeKind::kSphere) == kShapeSphere && uint32_t(ShapeKind::kDisk) == kShapeDisk &&
                  uint32_t(ShapeKind::kCylinder) == kShapeCylinder,
              "the kernels number the kinds as ShapeKind does");

ShapeRecord MakeShapeRecord(const AnalyticShape& shape, uint32_t prim) {
  ShapeRecord r{};
  const Matrix4& inv = shape.to_world.inverse_matrix();
  for (int row = 0; row < 3; ++row)
    for (int c = 0; c < 4; ++c) r.world_to_object[4 * row + c] = inv(row, c);
  r.kind = uint32_t(shape.kind);
  r.prim = prim;
  return r;
}

TreeVector<TriBlock> PackLeafBlocks(std::span<const LeafRange> leaves, uint32_t block_count,
                                    const LeafSource& source) {
  TreeVector<TriBlock> blocks(block_count + kSpareTriBlocks);
  FillNeverHit(blocks.data(), 1);
  FillNeverHit(blocks.data() + block_count, kSpareTriBlocks);
  if (source.packed()) PackLeaves(leaves, PackedCorners(*source.packed()), &blocks);
  else PackLeaves(leaves, MeshCorners(source), &blocks);
  return blocks;
}

void LeafRangeBounds(const LeafSource& source, uint32_t first, uint32_t count, float lo[3],
                     float hi[3]) {
  if (source.packed()) RangeBounds(PackedCorners(*source.packed()), first, count, lo, hi);
  else RangeBounds(MeshCorners(source), first, count, lo, hi);
}

}  // namespace lanes
