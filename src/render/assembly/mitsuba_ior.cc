// Mitsuba's IOR parameters: a number or one of its named materials.
#include <cmath>
#include <string>

#include "core/error.h"
#include "render/assembly/mitsuba_families.h"

namespace lanes {
namespace {

// Mitsuba's named indices of refraction (its documentation's table of IOR values, from
// standard optics references), for int_ior/ext_ior given as names.
struct NamedIor {
  const char* name;
  float ior;
};
constexpr NamedIor kNamedIors[] = {
    {"vacuum", 1.0f},        {"helium", 1.000036f},      {"hydrogen", 1.000132f},
    {"air", 1.000277f},      {"carbon dioxide", 1.00045f}, {"water", 1.3330f},
    {"acetone", 1.36f},      {"ethanol", 1.361f},        {"carbon tetrachloride", 1.461f},
    {"glycerol", 1.4729f},   {"benzene", 1.501f},        {"silicone oil", 1.52045f},
    {"bromine", 1.661f},     {"water ice", 1.31f},       {"fused quartz", 1.458f},
    {"pyrex", 1.470f},       {"acrylic glass", 1.49f},   {"polypropylene", 1.49f},
    {"bk7", 1.5046f},        {"sodium chloride", 1.544f}, {"amber", 1.55f},
    {"pet", 1.5750f},        {"diamond", 2.419f},
};

}  // namespace

float ReadMitsubaIor(const PropertyList& p, const char* name, float def) {
  if (!p.Has(name)) return def;
  float v;
  if (p.TypeOf(name) == PropertyType::kString) {
    const std::string s = p.GetString(name);
    bool found = false;
    for (const NamedIor& n : kNamedIors)
      if (s == n.name) {
        v = n.ior;
        found = true;
      }
    if (!found) throw Error(p.LocationOf(name), "unknown material '" + s + "' for '" + name + "' (e.g. air, water, bk7)");
  } else {
    v = p.GetFloat(name);
  }
  if (!std::isfinite(v) || !(v > 0))
    throw Error(p.LocationOf(name), std::string("'") + name + "' must be a positive index of refraction");
  return v;
}

}  // namespace lanes
