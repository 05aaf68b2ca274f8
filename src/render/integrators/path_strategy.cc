#include "render/integrators/path_strategy.h"

#include "scene/property_list.h"

namespace lanes {

bool PathStrategyFor(const std::string& type, const PropertyList& props, PathStrategy* out) {
  PathStrategy s;
  s.name = type;
  bool reads_max_depth = true;
  if (type == "direct" || type == "direct_ems") {
    // Emitters seen directly, plus one emitter sample at the first hit.
    s.emission = EmissionWeighting::kAfterDeltaOnly;
    s.max_depth = 2;
    s.bsdf_continuation = false;
    reads_max_depth = false;
  } else if (type == "direct_mats") {
    s.emitter_sampling = false;
    s.emission = EmissionWeighting::kAlways;
    s.max_depth = 2;
    reads_max_depth = false;
  } else if (type == "direct_mis") {
    s.max_depth = 2;
    reads_max_depth = false;
  } else if (type == "whitted") {
    s.emission = EmissionWeighting::kAfterDeltaOnly;
    s.delta_continuation_only = true;
  } else if (type == "path_mats") {
    s.emitter_sampling = false;
    s.emission = EmissionWeighting::kAlways;
  } else if (type == "path_ems" || type == "path_simple") {
    // path_simple: next-event estimation without MIS, so point lights still light the scene.
    s.emission = EmissionWeighting::kAfterDeltaOnly;
  } else if (type == "path" || type == "path_mis" || type == "mipath") {
    s.emission = EmissionWeighting::kMis;
  } else {
    return false;
  }
  if (reads_max_depth && props.Has("maxDepth")) {
    const int depth = props.GetInteger("maxDepth");
    if (depth < -1 || depth == 0 || depth > 1 << 16)
      throw Error(props.LocationOf("maxDepth"),
                  "'maxDepth' must be -1 (no limit) or between 1 and 65536, got " + std::to_string(depth));
    s.max_depth = depth;
  }
  *out = s;
  return true;
}

}  // namespace lanes
