#pragma once
// What every mesh fuzz target checks of a mesh its loader accepted.

#include "geometry/mesh_soa.h"

namespace lanes::fuzz {

/// Aborts (LANES_CHECK) unless the mesh is well formed (triangles, in-range indices, one
/// source index per triangle, normals and uvs per vertex or absent); a small one is also
/// built at every BVH width and traced with rays through its bounds against brute force.
void CheckLoadedMesh(const MeshSoA& mesh);

}  // namespace lanes::fuzz
