#pragma once
// Wavefront OBJ meshes into MeshSoA, through tinyobjloader plus the strict checks it lacks.

#include <string>
#include <string_view>

#include "core/transform.h"
#include "geometry/mesh_soa.h"

namespace lanes {

/// World-space vertex coordinates beyond this magnitude are refused. The watertight triangle
/// test works in single precision on coordinates relative to the ray origin and its
/// distance term grows with their cube: past about 1e12 it overflows and every hit is lost,
/// so such a mesh would render as nothing, silently. (Scale the scene down instead.)
inline constexpr float kMaxWorldCoordinate = 1e12f;

/// Loads an OBJ file, fan-triangulating polygons (Nori's rule), applying to_world to positions
/// and its inverse transpose to normals. Zero-area triangles are dropped and counted.
/// Throws Error naming the file (and line where known) for a missing, binary or malformed
/// file, non-finite numbers, coordinates beyond kMaxWorldCoordinate after to_world,
/// out-of-range indices, or a file with no triangles.
MeshSoA LoadObj(const std::string& path, const Transform& to_world = Transform());

/// The same from OBJ text already in memory (what LoadObj parses once the file is mapped);
/// `path` only names the source in messages. The fuzzer and the regression tests call it.
MeshSoA LoadObjText(std::string_view text, const std::string& path,
                    const Transform& to_world = Transform());

}  // namespace lanes
