// Mitsuba's conductor and roughconductor plugins (src/bsdfs/conductor.cpp,
// roughconductor.cpp) mapped onto lanes' kConductor and kMitsubaRoughConductor, with
// Mitsuba's parameter names, defaults and consistency rules.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "core/error.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"
#include "render/materials/conductor_presets.h"

namespace lanes {
namespace {

/// Throws at the first nested <texture> whose name is not one of `names` (nothing would read it).
void CheckTextureNames(const SceneNode& node, std::initializer_list<const char*> names) {
  for (const auto& child : node.children) {
    const bool known = std::any_of(names.begin(), names.end(), [&](const char* n) { return child->name == n; });
    if (!known)
      throw Error(child->location, "<bsdf type=\"" + node.type + "\"> takes no texture named '" + child->name + "'");
  }
}

/// A texture-valued parameter whose constant must be finite and at least 0.
TextureParam ReadNonNegative(const SceneNode& node, const char* name, Vec3 def) {
  const TextureParam param = ReadMitsubaTextureParam(node, name, def);
  if (param.IsConstant()) {
    const Vec3 v = param.value;
    for (int c = 0; c < 3; ++c)
      if (!(std::isfinite(v[c]) && v[c] >= 0))
        throw Error(node.properties.LocationOf(name), std::string("'") + name + "' must be finite and >= 0");
  }
  return param;
}

bool Given(const SceneNode& node, const char* name) {
  return node.properties.Has(name) || FindTextureChild(node, name) != nullptr;
}

std::string PresetNames() {
  std::string names;
  for (const ConductorPreset& p : ConductorPresets()) names += std::string(p.name) + ", ";
  return names + "none";
}

/// eta, k and specular_reflectance, shared by both plugins: eta (default 0) and k (default 1)
/// when eta is given or the material is "none" (Mitsuba's default, a perfect reflector), else
/// the named material's; giving both a material and eta is an error, as in Mitsuba.
void ReadConductorIor(const SceneNode& node, Bsdf* b) {
  const PropertyList& p = node.properties;
  const std::string material = p.GetString("material", "none");
  if (Given(node, "eta") || material == "none") {
    if (material != "none")
      throw Error(p.LocationOf("material"), "give either a material or eta and k, not both");
    b->conductor_eta = ReadNonNegative(node, "eta", Vec3(0.0f));
    b->conductor_k = ReadNonNegative(node, "k", Vec3(1.0f));
  } else {
    if (Given(node, "k"))
      throw Error(p.Has("k") ? p.LocationOf("k") : FindTextureChild(node, "k")->location,
                  "'k' is only read together with 'eta' (material '" + material + "' sets both)");
    const ConductorPreset* preset = FindConductorPreset(material);
    if (!preset)
      throw Error(p.LocationOf("material"),
                  "unknown conductor material '" + material + "' (lanes has: " + PresetNames() + ")");
    b->conductor_eta = TextureParam(preset->eta);
    b->conductor_k = TextureParam(preset->k);
  }
  b->specular_reflectance = ReadNonNegative(node, "specular_reflectance", Vec3(1.0f));
}

/// A roughness parameter as a float texture param (a constant must be finite and >= 0;
/// Mitsuba clamps it to 1e-4 at evaluation).
TextureParam ReadAlpha(const SceneNode& node, const char* name, float def) {
  return ReadNonNegative(node, name, Vec3(def));
}

}  // namespace

Bsdf MitsubaConductor(const SceneNode& node) {
  const PropertyList& p = node.properties;
  Bsdf b;
  if (node.type == "conductor") {
    CheckChildren(node, {{"texture", 3}});
    CheckTextureNames(node, {"eta", "k", "specular_reflectance"});
    b.type = BsdfType::kConductor;
    ReadConductorIor(node, &b);
    return b;
  }
  CheckChildren(node, {{"texture", 6}});
  CheckTextureNames(node, {"eta", "k", "specular_reflectance", "alpha", "alpha_u", "alpha_v"});
  b.type = BsdfType::kMitsubaRoughConductor;
  ReadConductorIor(node, &b);
  std::string distribution = p.GetString("distribution", "beckmann");
  std::transform(distribution.begin(), distribution.end(), distribution.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (distribution == "beckmann") {
    b.distribution = MicrofacetType::kBeckmann;
  } else if (distribution == "ggx") {
    b.distribution = MicrofacetType::kGgx;
  } else {
    throw Error(p.LocationOf("distribution"),
                "unknown microfacet distribution '" + distribution + "' (expected beckmann or ggx)");
  }
  b.sample_visible = p.GetBoolean("sample_visible", true);
  if (Given(node, "alpha_u") || Given(node, "alpha_v")) {
    if (!Given(node, "alpha_u") || !Given(node, "alpha_v"))
      throw Error(node.location, "roughconductor: both 'alpha_u' and 'alpha_v' must be given");
    if (Given(node, "alpha"))
      throw Error(node.location, "roughconductor: give either 'alpha' or 'alpha_u' and 'alpha_v'");
    b.alpha_u = ReadAlpha(node, "alpha_u", 0.1f);
    b.alpha_v = ReadAlpha(node, "alpha_v", 0.1f);
  } else {
    b.alpha_u = b.alpha_v = ReadAlpha(node, "alpha", 0.1f);
  }
  return b;
}

}  // namespace lanes
