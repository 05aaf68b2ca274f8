// Mitsuba's dielectric family (dielectric, thindielectric, roughdielectric) and plastics
// (plastic, roughplastic) mapped onto lanes' Bsdf, with Mitsuba 3's parameter names and
// defaults (src/bsdfs/*.cpp's documentation).
#include <algorithm>
#include <cctype>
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
/// A rough interface must separate different indices (Mitsuba refuses equal ones).
void ReadIors(const SceneNode& node, float int_default, bool must_differ, Bsdf* b) {
  b->int_ior = ReadMitsubaIor(node.properties, "int_ior", int_default);
  b->ext_ior = ReadMitsubaIor(node.properties, "ext_ior", kAir);
  if (must_differ && b->int_ior == b->ext_ior)
    throw Error(node.properties.Has("int_ior") ? node.properties.LocationOf("int_ior") : node.location,
                "<bsdf type=\"" + node.type + "\"> needs int_ior and ext_ior to differ");
}

bool Given(const SceneNode& node, const char* name) {
  return node.properties.Has(name) || FindTextureChild(node, name) != nullptr;
}

/// A roughness: a texture, or a number >= 0 (Mitsuba clamps it to 1e-4 and above).
TextureParam ReadRoughness(const SceneNode& node, const char* name, bool textures) {
  if (!textures && FindTextureChild(node, name))
    throw Error(FindTextureChild(node, name)->location, "<bsdf type=\"" + node.type + "\"> takes '" +
                                                            std::string(name) + "' as a number only");
  TextureParam t = ReadMitsubaTextureParam(node, name, Vec3(0.1f));
  if (t.IsConstant() && !(std::isfinite(t.value.x) && t.value.x >= 0))
    throw Error(node.properties.LocationOf(name), std::string("'") + name + "' must be a roughness >= 0");
  return t;
}

/// Mitsuba's microfacet parameters: distribution (beckmann, ggx; any case), sample_visible,
/// alpha or both alpha_u and alpha_v (textures where `textures`; differing only where
/// `anisotropic`).
void ReadMicrofacet(const SceneNode& node, bool textures, bool anisotropic, Bsdf* b) {
  const PropertyList& p = node.properties;
  std::string name = p.GetString("distribution", "beckmann");
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (name == "beckmann" || name == "ggx") {
    b->distribution = name == "ggx" ? MicrofacetType::kGgx : MicrofacetType::kBeckmann;
  } else {
    throw Error(p.LocationOf("distribution"), "unknown microfacet distribution '" + name + "' (expected beckmann or ggx)");
  }
  b->sample_visible = p.GetBoolean("sample_visible", true);
  if (Given(node, "alpha_u") || Given(node, "alpha_v")) {
    if (!Given(node, "alpha_u") || !Given(node, "alpha_v"))
      throw Error(node.location, "<bsdf type=\"" + node.type + "\">: give both 'alpha_u' and 'alpha_v'");
    if (Given(node, "alpha"))
      throw Error(node.location, "<bsdf type=\"" + node.type + "\">: give either 'alpha' or 'alpha_u' and 'alpha_v'");
    b->alpha_u = ReadRoughness(node, "alpha_u", textures);
    b->alpha_v = ReadRoughness(node, "alpha_v", textures);
    if (!anisotropic && b->alpha_u.value.x != b->alpha_v.value.x)
      throw Error(node.location, "<bsdf type=\"" + node.type + "\"> is isotropic (Mitsuba's roughplastic does not "
                                 "take an anisotropic distribution)");
  } else {
    b->alpha_u = b->alpha_v = ReadRoughness(node, "alpha", textures);
  }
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
    ReadMicrofacet(node, /*textures=*/true, /*anisotropic=*/true, &b);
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
  if (rough) ReadMicrofacet(node, /*textures=*/false, /*anisotropic=*/false, &b);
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
