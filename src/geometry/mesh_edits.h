#pragma once
// Changes Mitsuba's shape parameters make to a loaded mesh.

#include "geometry/mesh_soa.h"

namespace lanes {

/// Turns every triangle's front to the other side: reversed winding and negated vertex normals
/// (Mitsuba's flip_normals).
void FlipNormals(MeshSoA* mesh);

/// Drops the vertex normals, so that shading uses each triangle's own (Mitsuba's face_normals).
void DropVertexNormals(MeshSoA* mesh);

/// v → 1 − v for every texture coordinate.
void FlipTextureV(MeshSoA* mesh);

}  // namespace lanes
