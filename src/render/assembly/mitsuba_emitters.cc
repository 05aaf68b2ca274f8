// Mitsuba's <emitter> plugins mapped onto lanes' EmitterDesc, through the Nori loader where a
// plugin means the same as Nori's. Parameters, defaults and ranges are those Mitsuba 3
// documents for each plugin (src/emitters/*.cpp there).
#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"

namespace lanes {
namespace {

std::string Degrees(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// A colour parameter that must be finite and non-negative, `def` when absent.
Vec3 NonNegativeColor(const SceneNode& node, const char* name, Vec3 def) {
  const PropertyList& p = node.properties;
  const Vec3 c = p.GetColor(name, def);
  if (!IsFinite(c) || c.x < 0 || c.y < 0 || c.z < 0)
    throw Error(p.LocationOf(name), node.type + " emitter '" + name + "' must be finite and non-negative");
  return c;
}

/// Mitsuba's spot: intensity, cutoff_angle (20°), beam_width (¾ of the cutoff), an optional
/// projected texture, to_world.
EmitterDesc MitsubaSpot(const SceneNode& node) {
  CheckChildren(node, {{"texture", 1}});
  for (const auto& child : node.children)
    if (child->name != "texture")
      throw Error(child->location, "spot emitter: only 'texture' may be a texture ('" + child->name +
                                       "' cannot be spatially varying)");
  const PropertyList& p = node.properties;
  EmitterDesc desc;
  desc.type = EmitterType::kSpot;
  desc.location = node.location;
  desc.radiance = NonNegativeColor(node, "intensity", Vec3(1.0f));
  if (const SceneNode* texture = FindTextureChild(node, "texture")) desc.texture = MitsubaTexture(*texture);
  // A projected texture needs the cone inside the front hemisphere (its uv is x/z, y/z).
  const float max_cutoff = desc.texture ? 90.0f : 180.0f;
  desc.cutoff_angle = p.GetFloat("cutoff_angle", 20.0f);
  const bool cutoff_ok = desc.texture ? desc.cutoff_angle < max_cutoff : desc.cutoff_angle <= max_cutoff;
  if (!(desc.cutoff_angle > 0.0f) || !cutoff_ok)
    throw Error(p.LocationOf("cutoff_angle"), "spot emitter 'cutoff_angle' must be in (0, " + Degrees(max_cutoff) +
                                                  (desc.texture ? ")" : "]") + " degrees" +
                                                  (desc.texture ? " with a texture" : "") + ", got " +
                                                  Degrees(desc.cutoff_angle));
  desc.beam_width = p.GetFloat("beam_width", desc.cutoff_angle * 3.0f / 4.0f);
  if (!(desc.beam_width >= 0.0f && desc.beam_width <= desc.cutoff_angle))
    throw Error(p.LocationOf("beam_width"), "spot emitter 'beam_width' must be in [0, cutoff_angle = " +
                                                Degrees(desc.cutoff_angle) + "] degrees, got " +
                                                Degrees(desc.beam_width));
  desc.to_world = CheckedTransform(p, "to_world");
  return desc;
}

/// Mitsuba's directional: irradiance, and direction or to_world (the local +z axis); +z when
/// neither is given, as in Mitsuba.
EmitterDesc MitsubaDirectional(const SceneNode& node) {
  CheckChildren(node, {});
  const PropertyList& p = node.properties;
  EmitterDesc desc;
  desc.type = EmitterType::kDirectional;
  desc.location = node.location;
  desc.radiance = NonNegativeColor(node, "irradiance", Vec3(1.0f));
  Vec3 d(0.0f, 0.0f, 1.0f);
  const char* from = nullptr;
  if (p.Has("direction")) {
    if (p.Has("to_world"))
      throw Error(p.LocationOf("to_world"), "a directional emitter takes direction or to_world, not both");
    d = p.GetVector("direction");
    from = "direction";
  } else if (p.Has("to_world")) {
    d = CheckedTransform(p, "to_world").ApplyVector(Vec3(0.0f, 0.0f, 1.0f));
    from = "to_world";
  }
  const float len = Length(d);
  if (!(len > 0.0f) || !std::isfinite(len))
    throw Error(p.LocationOf(from), std::string("directional emitter '") + from +
                                        "' must give a finite, non-zero direction");
  desc.direction = d / len;
  return desc;
}

/// Mitsuba's envmap: filename, scale, to_world, mis_compensation; bilinear, as Mitsuba's.
EmitterDesc MitsubaEnvMap(const SceneNode& node) {
  CheckChildren(node, {});
  const PropertyList& p = node.properties;
  SceneNode view = NoriView(node, "envmap", {{"filename", "filename"}, {"scale", "scale"}, {"to_world", "toWorld"}});
  EmitterDesc desc = LoadEmitter(view);
  desc.type = EmitterType::kMitsubaEnvMap;
  desc.mis_compensation = p.GetBoolean("mis_compensation", false);
  // Mitsuba's own limit: the bilinear grid needs two columns and a row between the poles.
  if (desc.image->width < 2 || desc.image->height < 3)
    throw Error(p.LocationOf("filename"), "envmap image must be at least 2 x 3 pixels, got " +
                                              std::to_string(desc.image->width) + " x " +
                                              std::to_string(desc.image->height));
  return desc;
}

}  // namespace

EmitterDesc MitsubaAreaEmitter(const SceneNode& node) {
  CheckChildren(node, {{"texture", 1}});
  for (const auto& child : node.children)
    if (child->name != "radiance")
      throw Error(child->location, "area emitter: only 'radiance' may be a texture, not '" + child->name + "'");
  const TextureParam radiance = ReadMitsubaTextureParam(node, "radiance", Vec3(1.0f));
  SceneNode view = NoriView(node, "area", {});
  // A texture's own loader checks its values; the constant goes through Nori's checks.
  view.properties.SetColor("radiance", radiance.IsConstant() ? radiance.value : Vec3(0.0f),
                           node.properties.Has("radiance") ? node.properties.LocationOf("radiance") : node.location);
  EmitterDesc desc = LoadEmitter(view);
  desc.texture = radiance.texture;
  RejectUnread(node);
  return desc;
}

EmitterDesc MitsubaEmitter(const SceneNode& node) {
  const PropertyList& p = node.properties;
  EmitterDesc desc;
  if (node.type == "point") {
    CheckChildren(node, {});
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
    CheckChildren(node, {});
    // A uniform environment is a distant disk covering the whole sphere: uniform sphere
    // sampling, density 1/4π, as Mitsuba's constant emitter.
    SceneNode view = NoriView(node, "distantdisk", {{"radiance", "radiance"}});
    if (!view.properties.Has("radiance")) view.properties.SetColor("radiance", Vec3(1.0f), node.location);
    view.properties.SetFloat("thetaA", 180.0f, node.location);
    desc = LoadEmitter(view);
  } else if (node.type == "envmap") {
    desc = MitsubaEnvMap(node);
  } else if (node.type == "spot") {
    desc = MitsubaSpot(node);
  } else if (node.type == "directional") {
    desc = MitsubaDirectional(node);
  } else {
    UnknownType(node, "point, spot, directional, constant, envmap, or area inside a shape");
  }
  RejectUnread(node);
  return desc;
}

}  // namespace lanes
