#include "accel/bvh_stats.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_reduce.h>

#include <cmath>

namespace lanes {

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

}  // namespace lanes
