#pragma once
// The figures printed after a render or a BVH build, as text and as JSON.

#include <string>

#include "accel/accel.h"
#include "app/json_writer.h"
#include "core/group_digits.h"

namespace lanes {

/// Adds the BVH figures (triangles, build_ms, interior_nodes, leaf_nodes, avg_tris_per_leaf,
/// bytes_per_node, bvh_bytes, sah_cost, max_depth, bvh_width) to json.
void AddBvhStats(const BvhStats& stats, JsonObject* json);
/// One human-readable line of BVH figures.
std::string FormatBvhStats(const BvhStats& stats);

}  // namespace lanes
