#pragma once
// Surface descriptions read from the scene. The integrators of this version (normals, simple,
// ao, av) do not shade with them, but every scene's bsdf and emitter are checked and kept.

#include <string>

#include "core/vec.h"

namespace lanes {

/// A mesh's bsdf (Nori's defaults: diffuse, albedo 0.5) and optional area emitter.
struct MeshMaterial {
  std::string bsdf_type = "diffuse";
  Vec3 albedo{0.5f};
  float int_ior = 1.5046f, ext_ior = 1.000277f, alpha = 0.1f;
  Vec3 kd{0.5f};
  bool is_emitter = false;
  Vec3 radiance{0.0f};
};

}  // namespace lanes
