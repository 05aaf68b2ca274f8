#pragma once
// Mitsuba's named conductor materials (the `material` parameter of conductor and
// roughconductor), as the complex index of refraction eta + i·k in linear sRGB.

#include <string>
#include <vector>

#include "core/vec.h"

namespace lanes {

/// One named material: Mitsuba's data/ior/<name>.{eta,k}.spd spectra reduced to RGB the way
/// Mitsuba 3's RGB variants reduce them (tools/conductor_presets.py generates the table).
struct ConductorPreset {
  const char* name;
  Vec3 eta;
  Vec3 k;
};

/// Every preset lanes has the spectra for, sorted by name (conductor_presets.cc, generated).
const std::vector<ConductorPreset>& ConductorPresets();

/// The preset called `name` (case-sensitive, as Mitsuba's file names), or null. "none" is not
/// a preset: it is the perfect reflector eta = 0, k = 1 the BSDFs default to.
const ConductorPreset* FindConductorPreset(const std::string& name);

}  // namespace lanes
