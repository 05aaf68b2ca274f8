#include "accel/bvh_stats.h"

#include <cmath>

namespace lanes {
namespace {

double HalfArea(const Bvh2Node& n) {
  // Same double evaluation as the builder, so huge scenes do not overflow to inf here either.
  double ex = double(n.hi[0]) - n.lo[0], ey = double(n.hi[1]) - n.lo[1],
         ez = double(n.hi[2]) - n.lo[2];
  if (ex < 0 || ey < 0 || ez < 0) return 0.0;
  return ex * ey + ey * ez + ez * ex;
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

  uint64_t leaf_tris = 0;
  double cost = 0;
  for (const Bvh2Node& n : bvh.nodes) {
    const double area = HalfArea(n);
    if (n.IsLeaf()) {
      ++stats->leaf_nodes;
      leaf_tris += n.count;
      cost += area * n.count;  // intersection cost 1 per triangle
    } else {
      ++stats->interior_nodes;
      cost += area;  // traversal cost 1
    }
  }
  const double root_area = HalfArea(bvh.nodes[0]);
  stats->sah_cost =
      root_area > 0 && std::isfinite(root_area) && std::isfinite(cost) ? cost / root_area : 0.0;
  stats->avg_tris_per_leaf = double(leaf_tris) / double(stats->leaf_nodes);
}

}  // namespace lanes
