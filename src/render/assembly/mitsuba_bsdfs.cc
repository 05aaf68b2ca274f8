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
  for (const auto& child : node.children)
    if (child->tag != "texture" || child->name != "reflectance")
      throw Error(child->location, "<bsdf type=\"diffuse\"> takes only a <texture name=\"reflectance\">");
  Bsdf b = LoadBsdf(view);
  if (const SceneNode* texture = FindTextureChild(node, "reflectance")) b.albedo_texture = MitsubaTexture(*texture);
  return b;
}

}  // namespace

Bsdf MitsubaBsdf(const SceneNode& node) {
  const PropertyList& p = node.properties;
  Bsdf b;
  if (IsMitsubaComposite(node.type)) return MitsubaComposite(node);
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
    UnknownType(node, "diffuse, conductor, roughconductor, dielectric, twosided, blendbsdf, mask, null, "
                      "normalmap or bumpmap");
  }
  RejectUnread(node);
  return b;
}

}  // namespace lanes
