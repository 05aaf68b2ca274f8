// Mitsuba's dielectric family (dielectric, thindielectric) and plastics (plastic) mapped onto
// lanes' Bsdf, with Mitsuba 3's parameter names and defaults (src/bsdfs/*.cpp's documentation).
#include <string>

#include "core/error.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"

namespace lanes {
namespace {

// Mitsuba's default indices: bk7 glass or polypropylene inside, air outside.
constexpr float kBk7 = 1.5046f, kPolypropylene = 1.49f, kAir = 1.000277f;

/// Throws unless every nested <texture> of node is named after one of its texturable
/// parameters (an unread texture would otherwise vanish silently).
void CheckTextureNames(const SceneNode& node, std::initializer_list<const char*> names) {
  std::string list;
  for (const char* n : names) list += std::string(list.empty() ? "" : ", ") + n;
  for (const auto& child : node.children) {
    bool known = false;
    for (const char* n : names) known = known || child->name == n;
    if (!known)
      throw Error(child->location, "<texture name=\"" + child->name + "\"> is not a texturable parameter of <bsdf type=\"" +
                                       node.type + "\"> (expected name= one of " + list + ")");
  }
}

/// A reflectance or transmittance factor: a texture, or a colour with components in [0, 1]
/// (Mitsuba refuses RGB reflectances outside that range; beyond 1 the surface creates light).
TextureParam ReadFactor(const SceneNode& node, const char* name, float def) {
  TextureParam t = ReadMitsubaTextureParam(node, name, Vec3(def));
  const Vec3 v = t.value;
  if (t.IsConstant() && !(IsFinite(v) && v.x >= 0 && v.y >= 0 && v.z >= 0 && MaxComponent(v) <= 1))
    throw Error(node.properties.LocationOf(name), std::string("'") + name + "' must have components in [0, 1]");
  return t;
}

/// int_ior and ext_ior (numbers or Mitsuba's material names) with the given interior default.
void ReadIors(const SceneNode& node, float int_default, Bsdf* b) {
  b->int_ior = ReadMitsubaIor(node.properties, "int_ior", int_default);
  b->ext_ior = ReadMitsubaIor(node.properties, "ext_ior", kAir);
}

}  // namespace

Bsdf MitsubaDielectric(const SceneNode& node) {
  Bsdf b;
  b.type = node.type == "thindielectric" ? BsdfType::kThinDielectric : BsdfType::kDielectric;
  CheckChildren(node, {{"texture", 2}});
  CheckTextureNames(node, {"specular_reflectance", "specular_transmittance"});
  ReadIors(node, kBk7, &b);
  b.specular_reflectance = ReadFactor(node, "specular_reflectance", 1.0f);
  b.specular_transmittance = ReadFactor(node, "specular_transmittance", 1.0f);
  RejectUnread(node);
  return b;
}

Bsdf MitsubaPlastic(const SceneNode& node) {
  Bsdf b;
  b.type = BsdfType::kPlastic;
  CheckChildren(node, {{"texture", 2}});
  CheckTextureNames(node, {"diffuse_reflectance", "specular_reflectance"});
  ReadIors(node, kPolypropylene, &b);
  b.diffuse_reflectance = ReadFactor(node, "diffuse_reflectance", 0.5f);
  b.specular_reflectance = ReadFactor(node, "specular_reflectance", 1.0f);
  b.nonlinear = node.properties.GetBoolean("nonlinear", false);
  RejectUnread(node);
  return b;
}

}  // namespace lanes
