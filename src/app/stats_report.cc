#include "app/stats_report.h"

#include <cstdio>

namespace lanes {

void AddBvhStats(const BvhStats& s, JsonObject* json) {
  json->Add("triangles", s.triangles);
  json->Add("build_ms", s.build_ms);
  json->Add("bvh_width", s.bvh_width);
  json->Add("interior_nodes", s.interior_nodes);
  json->Add("leaf_nodes", s.leaf_nodes);
  json->Add("avg_tris_per_leaf", s.avg_tris_per_leaf);
  json->Add("bytes_per_node", s.bytes_per_node);
  json->Add("bvh_bytes", s.bvh_bytes);
  json->Add("sah_cost", s.sah_cost);
  json->Add("max_depth", s.max_depth);
}

std::string FormatBvhStats(const BvhStats& s) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "BVH%d: %s interior + %s leaf nodes, %.2f triangles/leaf, %llu B/node, %.1f MiB, "
                "SAH cost %.2f, depth %d",
                s.bvh_width, GroupDigits(s.interior_nodes).c_str(), GroupDigits(s.leaf_nodes).c_str(),
                s.avg_tris_per_leaf, (unsigned long long)s.bytes_per_node, double(s.bvh_bytes) / (1 << 20),
                s.sah_cost, s.max_depth);
  return buf;
}

}  // namespace lanes
