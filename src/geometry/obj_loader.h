#pragma once
// Wavefront OBJ meshes into MeshSoA, through tinyobjloader plus the strict checks it lacks.

#include <string>

#include "core/transform.h"
#include "geometry/mesh_soa.h"

namespace lanes {

/// Loads an OBJ file, fan-triangulating polygons (Nori's rule), applying to_world to positions
/// and its inverse transpose to normals. Zero-area triangles are dropped and counted.
/// Throws Error naming the file (and line where known) for a missing, binary or malformed
/// file, non-finite numbers, out-of-range indices, or a file with no triangles.
MeshSoA LoadObj(const std::string& path, const Transform& to_world = Transform());

}  // namespace lanes
