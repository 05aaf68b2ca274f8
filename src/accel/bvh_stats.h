#pragma once
// Tree figures for BvhStats, computed from a built binary tree.

#include "accel/accel.h"
#include "accel/bvh2.h"

namespace lanes {

/// Fills the node counts, leaf fill, node size, SAH cost, depth and width of `stats` from
/// `bvh`, and bvh_bytes with the node array only (the caller adds triangle storage).
/// Leaves triangles and build_ms alone. The SAH cost uses traversal cost 1 and intersection
/// cost 1 per triangle, areas relative to the root; it is 0 when the root box has no
/// (finite) area.
void FillBvh2Stats(const Bvh2& bvh, BvhStats* stats);

}  // namespace lanes
