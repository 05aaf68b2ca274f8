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
    if (b.type == BsdfType::kDielectric)
      throw Error(node.location, "a twosided dielectric makes no sense: a dielectric already has two sides");
    b.two_sided = true;
    RejectUnread(node);
    return b;
  }
  if (node.type == "diffuse") {
    b = Diffuse(node);
  } else if (node.type == "conductor" || node.type == "roughconductor") {
    b = MitsubaConductor(node);
  } else if (node.type == "dielectric") {
    CheckChildren(node, {});
    b.type = BsdfType::kDielectric;
    b.int_ior = ReadMitsubaIor(p, "int_ior", 1.5046f);  // Mitsuba's defaults: bk7 inside, air outside
    b.ext_ior = ReadMitsubaIor(p, "ext_ior", 1.000277f);
    for (const char* name : {"specular_reflectance", "specular_transmittance"})
      if (p.Has(name) && p.GetColor(name) != Vec3(1.0f))
        throw Error(p.LocationOf(name), std::string("'") + name + "' other than 1 is not supported yet");
  } else {
    UnknownType(node, "diffuse, conductor, roughconductor, dielectric or twosided");
  }
  RejectUnread(node);
  return b;
}

}  // namespace lanes
