// LoadBsdf: a <bsdf> node to a Bsdf, with Nori's defaults and lanes' value checks.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.h"
#include "core/log.h"
#include "render/materials/bsdf.h"
#include "render/materials/texture.h"
#include "scene/scene_node.h"

namespace lanes {
namespace {

constexpr float kMaxAlpha = 4.0f;

std::string Format(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", double(v));
  return buf;
}
std::string Format(Vec3 v) { return Format(v.x) + ", " + Format(v.y) + ", " + Format(v.z); }

/// Where a (possibly defaulted) property's problem should be reported.
const SourceLocation& WhereIs(const PropertyList& p, const char* name) {
  return p.Has(name) ? p.LocationOf(name) : p.object_location();
}

/// An index of refraction: finite and positive (0 or less has no optical meaning).
float ReadIor(const PropertyList& p, const char* name, float def) {
  const float v = p.GetFloat(name, def);
  if (!std::isfinite(v) || !(v > 0))
    throw Error(WhereIs(p, name), std::string("'") + name + "' must be a positive index of refraction, got " + Format(v));
  return v;
}

/// Roughness in (0, 4]: 0 would be a delta lobe (use mirror or dielectric), and beyond 4 the
/// lobes are flat to float precision, so a larger value is most likely a typo.
float ReadAlpha(const PropertyList& p, float def) {
  const float v = p.GetFloat("alpha", def);
  if (!std::isfinite(v) || !(v > 0) || !(v <= kMaxAlpha))
    throw Error(WhereIs(p, "alpha"), "'alpha' must be in (0, 4], got " + Format(v) +
                                         (v == 0 ? " (for a perfectly smooth surface use mirror or dielectric)" : ""));
  return v;
}

/// A colour whose components must be finite and at least 0.
Vec3 ReadNonNegativeColor(const PropertyList& p, const char* name, Vec3 def) {
  const Vec3 v = p.GetColor(name, def);
  if (!IsFinite(v) || v.x < 0 || v.y < 0 || v.z < 0)
    throw Error(WhereIs(p, name), std::string("'") + name + "' must have finite components >= 0, got " + Format(v));
  return v;
}

/// A reflectance: components in [0, 1]. Above 1 reflects more light than arrives; Nori renders
/// that anyway, so lanes does too but says so, unless `strict` (where the model breaks).
Vec3 ReadReflectance(const PropertyList& p, const char* name, Vec3 def, bool strict, const char* why) {
  const Vec3 v = ReadNonNegativeColor(p, name, def);
  if (MaxComponent(v) > 1) {
    const std::string message = std::string("'") + name + "' = " + Format(v) + " has a component above 1 (" + why + ")";
    if (strict) throw Error(WhereIs(p, name), message);
    Warn(WhereIs(p, name).ToString() + ": " + message);
  }
  return v;
}

void NoChildren(const SceneNode& node) {
  if (!node.children.empty())
    throw Error(node.children[0]->location, "<bsdf type=\"" + node.type + "\"> cannot contain <" +
                                                node.children[0]->tag + ">");
}

}  // namespace

Bsdf LoadBsdf(const SceneNode& node) {
  const PropertyList& p = node.properties;
  Bsdf b;
  if (node.type == "diffuse") {
    b.type = BsdfType::kDiffuse;
    b.albedo = ReadReflectance(p, "albedo", Vec3(0.5f), /*strict=*/false, "the surface creates energy");
    for (const auto& child : node.children) {
      if (child->tag != "texture")
        throw Error(child->location, "<bsdf type=\"diffuse\"> cannot contain <" + child->tag + ">; expected <texture>");
      // Diffuse has one texturable parameter, so an unnamed texture can only mean the albedo.
      if (!child->name.empty() && child->name != "albedo")
        throw Error(child->location, "<bsdf type=\"diffuse\"> has no texturable parameter '" + child->name +
                                         "' (expected name=\"albedo\")");
      if (b.albedo.texture)
        throw Error(child->location, "<bsdf type=\"diffuse\"> has a second albedo texture");
      b.albedo.texture = LoadTexture(*child);
      if (p.Has("albedo"))
        Warn(p.LocationOf("albedo").ToString() + ": 'albedo' is overridden by the albedo texture at " +
             child->location.ToString());
    }
  } else if (node.type == "mirror") {
    b.type = BsdfType::kMirror;
    NoChildren(node);
  } else if (node.type == "dielectric") {
    b.type = BsdfType::kDielectric;
    NoChildren(node);
    b.int_ior = ReadIor(p, "intIOR", 1.5046f);
    b.ext_ior = ReadIor(p, "extIOR", 1.000277f);
  } else if (node.type == "microfacet") {
    b.type = BsdfType::kMicrofacet;
    NoChildren(node);
    b.alpha = ReadAlpha(p, 0.1f);
    b.int_ior = ReadIor(p, "intIOR", 1.5046f);
    b.ext_ior = ReadIor(p, "extIOR", 1.000277f);
    // ks = 1 − max(kd) would turn negative: the specular lobe would subtract light.
    b.kd = ReadReflectance(p, "kd", Vec3(0.5f), /*strict=*/true, "the specular weight 1 - max(kd) would be negative");
  } else if (node.type == "roughconductor") {
    b.type = BsdfType::kRoughConductor;
    NoChildren(node);
    b.alpha = ReadAlpha(p, 0.1f);
    b.eta = ReadNonNegativeColor(p, "eta", Bsdf{}.eta);
    if (!(std::min(b.eta.x, std::min(b.eta.y, b.eta.z)) > 0))
      throw Error(WhereIs(p, "eta"), "'eta' must have components > 0, got " + Format(b.eta));
    b.k = ReadNonNegativeColor(p, "k", Bsdf{}.k);
  } else {
    throw Error(node.location, "unknown bsdf type '" + node.type +
                                   "' (expected diffuse, mirror, dielectric, microfacet or roughconductor)");
  }
  return b;
}

}  // namespace lanes
