#include "accel/leaf_packing.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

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
      : meshes_(source.meshes()), offsets_(source.offsets()), order_(source.order()) {}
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
    const size_t k = MeshOf(global);
    const uint32_t local = global - offsets_[k];
    const MeshSoA& mesh = *meshes_[k];
    __builtin_prefetch(&mesh.i0[local]);
    __builtin_prefetch(&mesh.i1[local]);
    __builtin_prefetch(&mesh.i2[local]);
  }
  void PrefetchCorners(uint32_t j) const {
    const uint32_t global = order_[j];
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
};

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
                        const uint32_t units = (leaf.count + kTriBlockSize - 1) / kTriBlockSize;
                        const uint32_t width = units * kTriBlockSize;
                        FillNeverHit(blocks->data() + leaf.block, units);
                        float* rows = (*blocks)[leaf.block].data;
                        for (uint32_t j = 0; j < leaf.count; ++j) {
                          float corner[9];
                          uint32_t prim;
                          tris.Get(leaf.first + j, corner, &prim);
                          for (int r = 0; r < 9; ++r) rows[r * width + j] = corner[r];
                          std::memcpy(rows + kPrimRow * width + j, &prim, sizeof(prim));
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
