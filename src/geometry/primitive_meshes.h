#pragma once
// Mitsuba's built-in flat shapes as triangle meshes, in world space.

#include "core/transform.h"
#include "geometry/mesh_soa.h"

namespace lanes {

/// Mitsuba's rectangle: [−1, 1]² in the z = 0 plane, front towards +z, uv = ((x+1)/2, (y+1)/2),
/// under to_world. Two triangles; the front is to_world's normal transform of +z (so a
/// mirroring to_world keeps Mitsuba's side).
MeshSoA RectangleMesh(const Transform& to_world);

/// Mitsuba's cube: [−1, 1]³, fronts outwards, each face its own four vertices with uv over
/// [0, 1]², under to_world (the same rule for mirroring transforms).
MeshSoA CubeMesh(const Transform& to_world);

}  // namespace lanes
