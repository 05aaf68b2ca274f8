#include "accel/bvh_stats.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "accel/wide_bvh.h"
#include "core/error.h"

namespace lanes {
namespace {

// The figures of a wide tree, gathered depth first. A node's children are visited in the
// order of the first block under each (a leaf's block, the least block in a node's subtree),
// which is the order the collapse placed them in: a node's leaves and the split nodes of
// its oversized leaves in slot order, then its other nodes in slot order.
template <int N>
class WideMeasure {
 public:
  explicit WideMeasure(const WideBvh& wide) : nodes_(wide.Nodes<N>()) {
    // Children come after their parent in the node array: one backward pass sees them first.
    first_block_.resize(wide.node_count);
    for (size_t i = wide.node_count; i-- > 0;) {
      uint32_t first = ~0u;
      for (int k = 0; k < N; ++k) {
        const uint32_t c = nodes_[i].child[k];
        if (c != kEmptyChild) first = std::min(first, IsLeafRef(c) ? LeafFirstBlock(c) : first_block_[c]);
      }
      first_block_[i] = first;
    }
  }

  // The figures of the tree whose root is `ref` with box (lo, hi).
  void Run(uint32_t ref, const float lo[3], const float hi[3]) {
    if (ref == kEmptyChild) return;
    if (IsLeafRef(ref)) Leaf(ref, lo, hi, 0);
    else Node(ref, lo, hi, 0);
  }

  uint64_t leaves = 0, triangles = 0;
  int max_depth = 0;
  double cost = 0;

 private:
  void Leaf(uint32_t ref, const float lo[3], const float hi[3], int depth) {
    const uint32_t count = LeafTriangleCount(ref);
    max_depth = std::max(max_depth, depth);
    ++leaves;
    triangles += count;
    cost += HalfArea(lo, hi) * count;  // intersection cost 1 per triangle
  }

  void Node(uint32_t index, const float lo[3], const float hi[3], int depth) {
    cost += HalfArea(lo, hi);  // traversal cost 1 per wide node
    const WideNode<N>& node = nodes_[index];
    int slot[N], n = 0;
    uint32_t key[N];
    // A stable insertion sort by first block: 16 children at most.
    for (int k = 0; k < N; ++k) {
      const uint32_t c = node.child[k];
      if (c == kEmptyChild) continue;
      const uint32_t first = IsLeafRef(c) ? LeafFirstBlock(c) : first_block_[c];
      int j = n++;
      for (; j > 0 && key[j - 1] > first; --j) {
        key[j] = key[j - 1];
        slot[j] = slot[j - 1];
      }
      key[j] = first;
      slot[j] = k;
    }
    for (int j = 0; j < n; ++j) {
      const int k = slot[j];
      const float child_lo[3] = {node.bounds[0][k], node.bounds[1][k], node.bounds[2][k]};
      const float child_hi[3] = {node.bounds[3][k], node.bounds[4][k], node.bounds[5][k]};
      const uint32_t c = node.child[k];
      if (IsLeafRef(c)) Leaf(c, child_lo, child_hi, depth + 1);
      else Node(c, child_lo, child_hi, depth + 1);
    }
  }

  const WideNode<N>* nodes_;
  std::vector<uint32_t> first_block_;
};

template <int N>
void Measure(const Bvh2& bvh, WideBvh* wide) {
  WideMeasure<N> m(*wide);
  if (!bvh.nodes.empty()) m.Run(wide->root, bvh.nodes[0].lo, bvh.nodes[0].hi);
  wide->leaf_count = m.leaves;
  wide->leaf_triangles = m.triangles;
  wide->max_depth = m.max_depth;
  const double root_area = bvh.nodes.empty() ? 0.0 : bvh.nodes[0].HalfArea();
  wide->sah_cost = root_area > 0 && std::isfinite(root_area) && std::isfinite(m.cost) ? m.cost / root_area : 0.0;
}

}  // namespace

void FillBvh2Stats(const Bvh2& bvh, BvhStats* stats) {
  stats->interior_nodes = 0;
  stats->leaf_nodes = 0;
  stats->bytes_per_node = sizeof(Bvh2Node);
  stats->bvh_bytes = bvh.nodes.size() * sizeof(Bvh2Node);
  stats->max_depth = bvh.max_depth;
  stats->bvh_width = 2;
  stats->sah_cost = 0;
  stats->avg_tris_per_leaf = 0;
  if (bvh.nodes.empty()) return;

  struct Sums {
    uint64_t leaves = 0, interior = 0, leaf_tris = 0;
    double cost = 0;
  };
  // Deterministic reduce: fixed chunks summed in a fixed tree, so the floating-point cost is
  // the same for any thread count, like the tree itself.
  const Sums sums = tbb::parallel_deterministic_reduce(
      tbb::blocked_range<size_t>(0, bvh.nodes.size(), 16 * 1024), Sums{},
      [&](const tbb::blocked_range<size_t>& r, Sums acc) {
        for (size_t i = r.begin(); i < r.end(); ++i) {
          const Bvh2Node& n = bvh.nodes[i];
          const double area = n.HalfArea();
          if (n.IsLeaf()) {
            ++acc.leaves;
            acc.leaf_tris += n.count;
            acc.cost += area * n.count;  // intersection cost 1 per triangle
          } else {
            ++acc.interior;
            acc.cost += area;  // traversal cost 1
          }
        }
        return acc;
      },
      [](Sums a, const Sums& b) {
        a.leaves += b.leaves;
        a.interior += b.interior;
        a.leaf_tris += b.leaf_tris;
        a.cost += b.cost;
        return a;
      });
  stats->leaf_nodes = sums.leaves;
  stats->interior_nodes = sums.interior;
  const uint64_t leaf_tris = sums.leaf_tris;
  const double cost = sums.cost;
  const double root_area = bvh.nodes[0].HalfArea();
  stats->sah_cost =
      root_area > 0 && std::isfinite(root_area) && std::isfinite(cost) ? cost / root_area : 0.0;
  stats->avg_tris_per_leaf = double(leaf_tris) / double(stats->leaf_nodes);
}

void MeasureWideBvh(const Bvh2& bvh, WideBvh* wide) {
  switch (wide->width) {
    case 4: return Measure<4>(bvh, wide);
    case 8: return Measure<8>(bvh, wide);
    case 16: return Measure<16>(bvh, wide);
    default: LANES_CHECK(false && "wide BVH width must be 4, 8 or 16");
  }
}

void FillWideBvhStats(const WideBvh& wide, BvhStats* stats) {
  stats->bvh_width = wide.width;
  stats->interior_nodes = wide.node_count;
  stats->leaf_nodes = wide.leaf_count;
  stats->avg_tris_per_leaf =
      wide.leaf_count ? double(wide.leaf_triangles) / double(wide.leaf_count) : 0.0;
  stats->bytes_per_node = wide.NodeBytes();
  stats->bvh_bytes = wide.Bytes();
  stats->sah_cost = wide.sah_cost;
  stats->max_depth = wide.max_depth;
}

}  // namespace lanes
