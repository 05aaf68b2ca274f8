// Mitsuba's <emitter> plugins mapped onto lanes' EmitterDesc, through the Nori loader where a
// plugin means the same as Nori's.
#include "core/error.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"

namespace lanes {

EmitterDesc MitsubaAreaEmitter(const SceneNode& node) {
  CheckChildren(node, {});
  SceneNode view = NoriView(node, "area", {{"radiance", "radiance"}});
  if (!view.properties.Has("radiance")) view.properties.SetColor("radiance", Vec3(1.0f), node.location);
  EmitterDesc desc = LoadEmitter(view);
  RejectUnread(node);
  return desc;
}

EmitterDesc MitsubaEmitter(const SceneNode& node) {
  CheckChildren(node, {});
  const PropertyList& p = node.properties;
  EmitterDesc desc;
  if (node.type == "point") {
    // Mitsuba gives the radiant intensity I (W/sr) and a position (or to_world's origin);
    // lanes' point light, like Nori's, takes the power Φ = 4π·I.
    SceneNode view = NoriView(node, "point", {});
    const Vec3 intensity = p.GetColor("intensity", Vec3(1.0f));
    view.properties.SetColor("power", intensity * (4 * kPi), p.Has("intensity") ? p.LocationOf("intensity") : node.location);
    Vec3 position(0.0f);
    if (p.Has("position")) {
      if (p.Has("to_world")) throw Error(p.LocationOf("to_world"), "a point emitter takes position or to_world, not both");
      position = p.GetPoint("position");
    } else if (p.Has("to_world")) {
      position = CheckedTransform(p, "to_world").ApplyPoint(Vec3(0.0f));
    }
    view.properties.SetPoint("position", position, node.location);
    desc = LoadEmitter(view);
  } else if (node.type == "constant") {
    // A uniform environment is a distant disk covering the whole sphere.
    SceneNode view = NoriView(node, "distantdisk", {{"radiance", "radiance"}});
    if (!view.properties.Has("radiance")) view.properties.SetColor("radiance", Vec3(1.0f), node.location);
    view.properties.SetFloat("thetaA", 180.0f, node.location);
    desc = LoadEmitter(view);
  } else if (node.type == "envmap") {
    // lanes' envmap uses Mitsuba's latitude-longitude orientation (render/lights/lat_long.h).
    SceneNode view = NoriView(node, "envmap", {{"filename", "filename"}, {"scale", "scale"}, {"to_world", "toWorld"}});
    desc = LoadEmitter(view);
  } else {
    UnknownType(node, "point, constant, envmap, or area inside a shape");
  }
  RejectUnread(node);
  return desc;
}

}  // namespace lanes
