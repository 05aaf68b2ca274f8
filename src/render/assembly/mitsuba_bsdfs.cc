// Mitsuba's <bsdf> plugins mapped onto lanes' Bsdf, through the Nori loader where a plugin
// means the same as Nori's (so the value checks are shared). One dispatch here; each family's
// mapping may live in its own mitsuba_*.cc file.
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"
#include "render/materials/texture.h"

namespace lanes {
namespace {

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
    if (b.type == BsdfType::kDielectric || b.type == BsdfType::kRoughDielectric)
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
  } else if (node.type == "dielectric" || node.type == "thindielectric" || node.type == "roughdielectric") {
    b = MitsubaDielectric(node);
  } else if (node.type == "plastic" || node.type == "roughplastic") {
    b = MitsubaPlastic(node);
  } else {
    UnknownType(node, "diffuse, conductor, roughconductor (ggx), dielectric, thindielectric, roughdielectric, "
                      "plastic, roughplastic or twosided");
  }
  RejectUnread(node);
  return b;
}

}  // namespace lanes
