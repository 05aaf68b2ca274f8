// Mitsuba's dielectric family (dielectric, thindielectric, roughdielectric) and plastics
// (plastic, roughplastic) mapped onto lanes' Bsdf, with Mitsuba 3's parameter names and
// defaults (src/bsdfs/*.cpp's documentation).
#include <cmath>
#include <string>

#include "core/error.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"
#include "render/materials/rough_plastic_terms.h"

namespace lanes {
namespace {

// Mitsuba's default indices: bk7 glass or polypropylene inside, air outside.
constexpr float kBk7 = 1.5046f, kPolypropylene = 1.49f, kAir = 1.000277f;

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
/// A rough interface must separate different indices (Mitsuba refuses equal ones).
void ReadIors(const SceneNode& node, float int_default, bool must_differ, Bsdf* b) {
  b->int_ior = ReadMitsubaIor(node.properties, "int_ior", int_default);
  b->ext_ior = ReadMitsubaIor(node.properties, "ext_ior", kAir);
  if (must_differ && b->int_ior == b->ext_ior)
    throw Error(node.properties.Has("int_ior") ? node.properties.LocationOf("int_ior") : node.location,
                "<bsdf type=\"" + node.type + "\"> needs int_ior and ext_ior to differ");
}

}  // namespace

Bsdf MitsubaDielectric(const SceneNode& node) {
  Bsdf b;
  const bool rough = node.type == "roughdielectric";
  b.type = rough ? BsdfType::kRoughDielectric
                 : node.type == "thindielectric" ? BsdfType::kThinDielectric : BsdfType::kDielectric;
  if (rough) {
    CheckChildren(node, {{"texture", 5}});
    CheckTextureNames(node, {"specular_reflectance", "specular_transmittance", "alpha", "alpha_u", "alpha_v"});
    ReadMitsubaMicrofacet(node, /*textures=*/true, /*anisotropic=*/true, &b);
  } else {
    CheckChildren(node, {{"texture", 2}});
    CheckTextureNames(node, {"specular_reflectance", "specular_transmittance"});
  }
  ReadIors(node, kBk7, rough, &b);
  b.specular_reflectance = ReadFactor(node, "specular_reflectance", 1.0f);
  b.specular_transmittance = ReadFactor(node, "specular_transmittance", 1.0f);
  RejectUnread(node);
  return b;
}

Bsdf MitsubaPlastic(const SceneNode& node) {
  Bsdf b;
  const bool rough = node.type == "roughplastic";
  b.type = rough ? BsdfType::kRoughPlastic : BsdfType::kPlastic;
  CheckChildren(node, {{"texture", 2}});
  CheckTextureNames(node, {"diffuse_reflectance", "specular_reflectance"});
  if (rough) ReadMitsubaMicrofacet(node, /*textures=*/false, /*anisotropic=*/false, &b);
  ReadIors(node, kPolypropylene, rough, &b);
  b.diffuse_reflectance = ReadFactor(node, "diffuse_reflectance", 0.5f);
  b.specular_reflectance = ReadFactor(node, "specular_reflectance", 1.0f);
  b.nonlinear = node.properties.GetBoolean("nonlinear", false);
  RejectUnread(node);
  // Mitsuba tabulates the rough coat's transmittance once per BSDF, when it is made.
  if (rough) PrepareRoughPlastic(&b);
  return b;
}

}  // namespace lanes
