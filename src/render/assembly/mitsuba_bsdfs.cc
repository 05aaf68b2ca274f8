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
  if (const SceneNode* texture = FindTextureChild(node, "reflectance")) b.albedo.texture = MitsubaTexture(*texture);
  return b;
}

}  // namespace

Bsdf MitsubaBsdf(const SceneNode& node) {
  Bsdf b;
  if (IsMitsubaComposite(node.type)) return MitsubaComposite(node);
  if (node.type == "diffuse") {
    b = Diffuse(node);
  } else if (node.type == "conductor" || node.type == "roughconductor") {
    b = MitsubaConductor(node);
  } else if (node.type == "dielectric" || node.type == "thindielectric" || node.type == "roughdielectric") {
    b = MitsubaDielectric(node);
  } else if (node.type == "plastic" || node.type == "roughplastic") {
    b = MitsubaPlastic(node);
  } else {
    UnknownType(node, "diffuse, conductor, roughconductor, dielectric, thindielectric, roughdielectric, plastic, "
                      "roughplastic, twosided, blendbsdf, mask, null, normalmap or bumpmap");
  }
  RejectUnread(node);
  return b;
}

}  // namespace lanes
