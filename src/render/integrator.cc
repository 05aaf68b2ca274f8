#include "render/integrator.h"

#include "scene/property_list.h"

namespace lanes {

std::unique_ptr<Integrator> MakeIntegrator(const std::string& type, const PropertyList& props,
                                           const SourceLocation& where) {
  if (type == "normals") return MakeNormalsIntegrator();
  if (type == "simple") {
    const Vec3 position = props.GetPoint("position");  // read in this order for the messages
    return MakeSimpleIntegrator(position, props.GetColor("energy"));
  }
  if (type == "ao") return MakeAoIntegrator();
  if (type == "av") {
    const float length = props.GetFloat("length");
    if (!(length > 0)) throw Error(props.LocationOf("length"), "av 'length' must be positive");
    return MakeAvIntegrator(length);
  }
  static const char* kLater[] = {"direct", "direct_ems", "direct_mats", "direct_mis", "whitted",
                                 "path_simple", "path", "path_mats", "path_ems", "path_mis",
                                 "mipath", "photonmapper"};
  for (const char* t : kLater)
    if (type == t)
      throw Error(where, "integrator '" + type +
                             "' is not implemented in this version of lanes (available: normals, simple, ao, av)");
  throw Error(where, "unknown integrator type '" + type + "' (expected normals, simple, ao or av)");
}

}  // namespace lanes
