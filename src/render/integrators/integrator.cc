#include "render/integrators/integrator.h"

#include "render/integrators/path_strategy.h"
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
  PathStrategy strategy;
  if (PathStrategyFor(type, props, &strategy)) return MakePathIntegrator(strategy);
  if (type == "photonmapper") return MakePhotonMapper(props);
  throw Error(where, "unknown integrator type '" + type +
                         "' (expected normals, simple, ao, av, direct, direct_ems, direct_mats, direct_mis, whitted, "
                         "path_simple, path, path_mats, path_ems, path_mis, mipath or photonmapper)");
}

}  // namespace lanes
