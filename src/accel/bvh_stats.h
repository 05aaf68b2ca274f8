#pragma once
// Tree figures, computed apart from building: BvhStats from a binary or a wide tree, and a
// wide tree's own figures from its nodes.

#include "accel/accel.h"
#include "accel/bvh2.h"

namespace lanes {

struct WideBvh;

/// Fills the node counts, leaf fill, node size, SAH cost, depth and width of `stats` from
/// `bvh`, and bvh_bytes with the node array only (the caller adds triangle storage).
/// Leaves triangles and build_ms alone. The SAH cost uses traversal cost 1 and intersection
/// cost 1 per triangle, areas relative to the root; it is 0 when the root box has no
/// (finite) area.
void FillBvh2Stats(const Bvh2& bvh, BvhStats* stats);

/// Fills wide->leaf_count, leaf_triangles, max_depth and sah_cost from its nodes, for the
/// wide tree collapsed from `bvh` (whose root box is the wide root's). The SAH cost counts 1
/// per wide node and 1 per leaf triangle, areas relative to the root, summed in the order
/// the collapse placed the leaves (each node just before its first leaf): the order of its
/// depth-first emission, whatever the node layout. 0 when the root box has no (finite) area.
void MeasureWideBvh(const Bvh2& bvh, WideBvh* wide);

/// Fills the node counts, leaf fill, node size, bytes (nodes and blocks), SAH cost, depth and
/// width of `stats` from `wide`; leaves triangles and build_ms alone.
void FillWideBvhStats(const WideBvh& wide, BvhStats* stats);

}  // namespace lanes
