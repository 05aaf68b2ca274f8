#pragma once
// One entry point for every mesh file format lanes reads, chosen by the file's extension.

#include <cstdint>
#include <string>

#include "core/transform.h"
#include "geometry/mesh_finish.h"
#include "geometry/mesh_soa.h"

namespace lanes {

/// True for the extensions LoadMeshFile reads (.obj, .ply, .serialized, any case).
bool IsMeshFileName(const std::string& path);

/// Loads an OBJ (LoadObj), PLY (LoadPly) or Mitsuba .serialized file (its first shape,
/// LoadSerialized) by extension, in world space, then applies `options`. Throws Error naming
/// the file for an extension it does not know, and whatever the format's loader throws.
MeshSoA LoadMeshFile(const std::string& path, const Transform& to_world = Transform(),
                     const MeshOptions& options = MeshOptions());

/// Shape `shape_index` of a .serialized file (LoadSerialized), then `options`.
MeshSoA LoadSerialized(const std::string& path, uint32_t shape_index, const Transform& to_world,
                       const MeshOptions& options);

}  // namespace lanes
