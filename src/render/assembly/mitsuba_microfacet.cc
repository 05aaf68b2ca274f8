// Mitsuba's microfacet parameters, read the same way for every rough BSDF (roughconductor,
// roughdielectric, roughplastic): distribution, sample_visible, alpha or alpha_u and alpha_v.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "core/error.h"
#include "render/assembly/mitsuba_families.h"

namespace lanes {
namespace {

/// A roughness: a texture (where `textures`), or a number >= 0 (Mitsuba clamps it to 1e-4).
TextureParam ReadRoughness(const SceneNode& node, const char* name, bool textures) {
  if (!textures && FindTextureChild(node, name))
    throw Error(FindTextureChild(node, name)->location, "<bsdf type=\"" + node.type + "\"> takes '" +
                                                            std::string(name) + "' as a number only");
  TextureParam t = ReadMitsubaTextureParam(node, name, Vec3(0.1f));
  if (t.IsConstant() && !(std::isfinite(t.value.x) && t.value.x >= 0))
    throw Error(node.properties.LocationOf(name),
                std::string("'") + name + "' must be finite and >= 0 (a roughness)");
  return t;
}

}  // namespace

void ReadMitsubaMicrofacet(const SceneNode& node, bool textures, bool anisotropic, Bsdf* b) {
  const PropertyList& p = node.properties;
  std::string name = p.GetString("distribution", "beckmann");
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (name != "beckmann" && name != "ggx")
    throw Error(p.LocationOf("distribution"), "unknown microfacet distribution '" + name + "' (expected beckmann or ggx)");
  b->distribution = name == "ggx" ? MicrofacetType::kGgx : MicrofacetType::kBeckmann;
  b->sample_visible = p.GetBoolean("sample_visible", true);
  const bool u = GivenAsValueOrTexture(node, "alpha_u"), v = GivenAsValueOrTexture(node, "alpha_v");
  if (u || v) {
    if (!u || !v) throw Error(node.location, "<bsdf type=\"" + node.type + "\">: give both 'alpha_u' and 'alpha_v'");
    if (GivenAsValueOrTexture(node, "alpha"))
      throw Error(node.location, "<bsdf type=\"" + node.type + "\">: give either 'alpha' or 'alpha_u' and 'alpha_v'");
    b->alpha_u = ReadRoughness(node, "alpha_u", textures);
    b->alpha_v = ReadRoughness(node, "alpha_v", textures);
    if (!anisotropic && b->alpha_u.value.x != b->alpha_v.value.x)
      throw Error(node.location, "<bsdf type=\"" + node.type + "\"> is isotropic (Mitsuba's " + node.type +
                                     " does not take an anisotropic distribution)");
  } else {
    b->alpha_u = b->alpha_v = ReadRoughness(node, "alpha", textures);
  }
}

}  // namespace lanes
