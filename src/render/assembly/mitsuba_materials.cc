// Mitsuba's <bsdf> and <emitter> plugins mapped onto lanes' Bsdf and EmitterDesc, through the
// Nori loaders where a plugin means the same as Nori's (so the value checks are shared).
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"
#include "render/materials/texture.h"

namespace lanes {
namespace {

// Mitsuba's named indices of refraction (its documentation's table of IOR values, from
// standard optics references), for int_ior/ext_ior given as names.
struct NamedIor {
  const char* name;
  float ior;
};
constexpr NamedIor kNamedIors[] = {
    {"vacuum", 1.0f},        {"helium", 1.000036f},      {"hydrogen", 1.000132f},
    {"air", 1.000277f},      {"carbon dioxide", 1.00045f}, {"water", 1.3330f},
    {"acetone", 1.36f},      {"ethanol", 1.361f},        {"carbon tetrachloride", 1.461f},
    {"glycerol", 1.4729f},   {"benzene", 1.501f},        {"silicone oil", 1.52045f},
    {"bromine", 1.661f},     {"water ice", 1.31f},       {"fused quartz", 1.458f},
    {"pyrex", 1.470f},       {"acrylic glass", 1.49f},   {"polypropylene", 1.49f},
    {"bk7", 1.5046f},        {"sodium chloride", 1.544f}, {"amber", 1.55f},
    {"pet", 1.5750f},        {"diamond", 2.419f},
};

/// An IOR parameter given as a number or one of Mitsuba's names; `def` when absent.
float ReadIor(const PropertyList& p, const char* name, float def) {
  if (!p.Has(name)) return def;
  float v;
  if (p.TypeOf(name) == PropertyType::kString) {
    const std::string s = p.GetString(name);
    bool found = false;
    for (const NamedIor& n : kNamedIors)
      if (s == n.name) {
        v = n.ior;
        found = true;
      }
    if (!found) throw Error(p.LocationOf(name), "unknown material '" + s + "' for '" + name + "' (e.g. air, water, bk7)");
  } else {
    v = p.GetFloat(name);
  }
  if (!std::isfinite(v) || !(v > 0))
    throw Error(p.LocationOf(name), std::string("'") + name + "' must be a positive index of refraction");
  return v;
}

/// The <bsdf> copy in Nori's dialect with `reflectance` as a diffuse albedo (colour or texture).
Bsdf Diffuse(const SceneNode& node) {
  SceneNode view = NoriView(node, "diffuse", {{"reflectance", "albedo"}});
  for (const auto& child : node.children) {
    if (child->tag != "texture" || child->name != "reflectance")
      throw Error(child->location, "<bsdf type=\"diffuse\"> takes only a <texture name=\"reflectance\">");
    if (child->type != "bitmap") UnknownType(*child, "bitmap");
    SceneNode texture = NoriView(*child, "bitmap", {{"filename", "filename"}});
    texture.name = "albedo";
    RejectUnread(*child);
    view.children.push_back(std::make_unique<SceneNode>(std::move(texture)));
  }
  return LoadBsdf(view);
}

}  // namespace

Bsdf MitsubaBsdf(const SceneNode& node) {
  const PropertyList& p = node.properties;
  Bsdf b;
  if (node.type == "twosided") {
    if (node.children.size() != 1 || node.children[0]->tag != "bsdf")
      throw Error(node.location, "<bsdf type=\"twosided\"> needs exactly one nested <bsdf> (lanes does not "
                                 "take a different BSDF for the back)");
    b = MitsubaBsdf(*node.children[0]);
    if (b.type == BsdfType::kDielectric)
      throw Error(node.location, "a twosided dielectric makes no sense: a dielectric already has two sides");
    b.two_sided = true;
    RejectUnread(node);
    return b;
  }
  if (node.type == "diffuse") {
    b = Diffuse(node);
  } else if (node.type == "conductor") {
    CheckChildren(node, {});
    // Until conductors have their Fresnel term, a smooth conductor is an ideal mirror, which is
    // Mitsuba's conductor with material="none".
    const std::string material = p.GetString("material", "none");
    if (material != "none" || p.Has("eta") || p.Has("k"))
      throw Error(p.Has("material") ? p.LocationOf("material") : p.LocationOf(p.Has("eta") ? "eta" : "k"),
                  "a conductor's material, eta and k are not supported yet (only material=\"none\", a mirror)");
    if (p.Has("specular_reflectance") && p.GetColor("specular_reflectance") != Vec3(1.0f))
      throw Error(p.LocationOf("specular_reflectance"), "'specular_reflectance' other than 1 is not supported yet");
    b.type = BsdfType::kMirror;
  } else if (node.type == "roughconductor") {
    CheckChildren(node, {});
    const std::string distribution = p.GetString("distribution", "beckmann");
    if (distribution != "ggx")
      throw Error(p.Has("distribution") ? p.LocationOf("distribution") : node.location,
                  "roughconductor distribution '" + distribution + "' is not supported yet (only ggx)");
    if (p.Has("material")) throw Error(p.LocationOf("material"), "named conductor materials are not supported yet");
    const bool given = p.Has("eta") || p.Has("k");
    SceneNode view = NoriView(node, "roughconductor", {{"alpha", "alpha"}, {"eta", "eta"}, {"k", "k"}});
    b = LoadBsdf(view);
    if (!given) {
      // Mitsuba's default material "none": a conductor reflecting everything, which the exact
      // Fresnel term gives for eta = 0, k = 1 (F = 1 at every angle).
      b.eta = Vec3(0.0f);
      b.k = Vec3(1.0f);
    }
  } else if (node.type == "dielectric") {
    CheckChildren(node, {});
    b.type = BsdfType::kDielectric;
    b.int_ior = ReadIor(p, "int_ior", 1.5046f);  // Mitsuba's defaults: bk7 inside, air outside
    b.ext_ior = ReadIor(p, "ext_ior", 1.000277f);
    for (const char* name : {"specular_reflectance", "specular_transmittance"})
      if (p.Has(name) && p.GetColor(name) != Vec3(1.0f))
        throw Error(p.LocationOf(name), std::string("'") + name + "' other than 1 is not supported yet");
  } else {
    UnknownType(node, "diffuse, conductor, roughconductor (ggx), dielectric or twosided");
  }
  RejectUnread(node);
  return b;
}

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
