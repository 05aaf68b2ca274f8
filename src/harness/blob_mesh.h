#pragma once
// A generated mesh for benchmarks and tests, so that neither needs mesh files.

#include <cstdint>
#include <string>

#include "geometry/mesh_soa.h"

namespace lanes {

/// A closed, star-shaped "asteroid" of about `target_triangles` triangles (12 n^2 for the
/// nearest n): an equal-angle cube-sphere with n x n quads per face, its radius displaced by
/// fractal value noise. Triangles come in grid order, so neighbours in memory are neighbours
/// in space as in scanned meshes; shared vertices are shared, so it is watertight; radial
/// displacement keeps it free of self-intersections. Deterministic for a seed.
MeshSoA GenerateBlobMesh(uint64_t target_triangles, uint64_t seed = 7);

/// "10k", "1M", "4M": a triangle count in the short form benchmark names use.
std::string ShortCount(uint64_t n);

}  // namespace lanes
