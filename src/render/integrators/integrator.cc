#include "render/integrators/integrator.h"

#include "render/integrators/particle_tracer.h"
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
  if (type == "ptracer") {
    // lanes' extension: Mitsuba's particle tracer, with Mitsuba's parameter names.
    ParticleTracerOptions o;
    o.max_depth = props.GetInteger("max_depth", -1);
    o.rr_depth = props.GetInteger("rr_depth", 5);
    o.hide_emitters = props.GetBoolean("hide_emitters", false);
    if (o.max_depth < -1) throw Error(props.LocationOf("max_depth"), "ptracer 'max_depth' must be -1 or more");
    if (o.rr_depth < 1) throw Error(props.LocationOf("rr_depth"), "ptracer 'rr_depth' must be at least 1");
    return std::make_unique<ParticleTracer>(o);
  }
  throw Error(where, "unknown integrator type '" + type +
                         "' (expected normals, simple, ao, av, direct, direct_ems, direct_mats, direct_mis, whitted, "
                         "path_simple, path, path_mats, path_ems, path_mis, mipath, photonmapper or ptracer)");
}

}  // namespace lanes
