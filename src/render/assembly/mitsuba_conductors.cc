// Mitsuba's conductor and roughconductor plugins (src/bsdfs/conductor.cpp,
// roughconductor.cpp) mapped onto lanes' kConductor and kMitsubaRoughConductor, with
// Mitsuba's parameter names, defaults and consistency rules.
#include <cmath>
#include <string>

#include "core/error.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"
#include "render/materials/conductor_presets.h"

namespace lanes {
namespace {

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
  if (GivenAsValueOrTexture(node, "eta") || material == "none") {
    if (material != "none")
      throw Error(p.LocationOf("material"), "give either a material or eta and k, not both");
    b->conductor_eta = ReadNonNegative(node, "eta", Vec3(0.0f));
    b->conductor_k = ReadNonNegative(node, "k", Vec3(1.0f));
  } else {
    if (GivenAsValueOrTexture(node, "k"))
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

}  // namespace

Bsdf MitsubaConductor(const SceneNode& node) {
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
  ReadMitsubaMicrofacet(node, /*textures=*/true, /*anisotropic=*/true, &b);
  return b;
}

}  // namespace lanes
