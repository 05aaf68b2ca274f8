#pragma once
// PLY (Stanford polygon) meshes into MeshSoA: ascii and binary of either byte order, with
// optional normals and uvs, polygons fan-split and triangle strips unrolled.

#include <string>
#include <string_view>

#include "core/transform.h"
#include "geometry/mesh_soa.h"

namespace lanes {

/// Loads a PLY file. Reads the `vertex` element's x, y, z (any scalar type), nx, ny, nz when
/// all three are there, and uvs named u/v, s/t, texture_u/texture_v or texture_s/texture_t;
/// the `face` element's list `vertex_indices` (or `vertex_index`), fan-split as OBJ polygons
/// are; and a `tristrips` element's list `vertex_indices`, where -1 ends a strip and every
/// second triangle of a strip has its first two corners swapped (so all share one winding,
/// as in Stanford's scans). Other elements and properties are skipped. Applies to_world
/// and finishes the mesh as LoadObj does (FinishMesh). uvs are taken as they are: Mitsuba's
/// ply plugin does not flip v either. With read_attributes, the vertex and face elements'
/// other scalar properties become MeshSoA::attributes as Mitsuba 3 groups and converts them
/// (ply::FindAttributes, ply::AttributeValue); a face attribute's value goes to every
/// triangle of its polygon.
/// Throws Error naming the file and, for ascii, the line, else the element and record, with
/// what was wrong: header errors, a truncated body, bytes left over after the last
/// element, non-finite or out-of-float-range values, out-of-range indices, faces with fewer
/// than 3 corners, a missing vertex element or x/y/z property, no faces at all.
MeshSoA LoadPly(const std::string& path, const Transform& to_world = Transform(), bool read_attributes = false);

/// The same from a whole PLY file already in memory; `path` only names it in messages. The
/// fuzzer and the tests call it.
MeshSoA LoadPlyBytes(std::string_view data, const std::string& path, const Transform& to_world = Transform(),
                     bool read_attributes = false);

}  // namespace lanes
