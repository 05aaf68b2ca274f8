#pragma once
// Mitsuba's .serialized meshes into MeshSoA: a file of zlib-compressed shapes with a table
// of their offsets at the end (the format documented with Mitsuba 3's serialized plugin).

#include <cstdint>
#include <string>
#include <string_view>

#include "core/transform.h"
#include "geometry/mesh_soa.h"

namespace lanes {

/// Loads shape `shape_index` (0-based, Mitsuba's shape_index) of a .serialized file of
/// format version 3 or 4: positions, and normals and uvs where its flags say so, in single
/// or double precision (vertex colours are skipped); the file's face-normals flag drops the
/// normals as Mitsuba's face_normals does. Applies to_world and finishes the mesh as
/// LoadObj does (FinishMesh). Throws Error naming the file and shape with what was wrong: bad
/// magic or version, a shape_index past the file's shape count, a corrupt offset table, a
/// truncated or corrupt zlib stream, data longer or shorter than the shape's counts,
/// non-finite values, out-of-range indices.
MeshSoA LoadSerialized(const std::string& path, uint32_t shape_index = 0, const Transform& to_world = Transform());

/// The same from a whole .serialized file already in memory; `path` only names it in
/// messages. The fuzzer and the tests call it.
MeshSoA LoadSerializedBytes(std::string_view data, const std::string& path, uint32_t shape_index = 0,
                            const Transform& to_world = Transform());

}  // namespace lanes
