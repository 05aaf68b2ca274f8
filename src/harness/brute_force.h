#pragma once
// The reference every accelerator is checked against: each ray against every triangle, with
// the same watertight test and tie-break as the BVH, so results must match exactly.

#include <cstdint>
#include <span>
#include <vector>

#include "accel/bvh_traversal.h"
#include "core/ray_batch.h"
#include "geometry/mesh_soa.h"

namespace lanes {

/// Closest hit of `ray` in [tnear, tfar] over all triangles of `meshes` (global prim = mesh
/// offset + local index); among hits at exactly equal t the lowest prim wins.
TriangleHit BruteForceClosest(std::span<const MeshSoA* const> meshes, const Ray& ray);
/// Whether `ray` hits any triangle in [tnear, tfar].
bool BruteForceAny(std::span<const MeshSoA* const> meshes, const Ray& ray);

/// Batch forms with the Accel::Intersect / Accel::Occluded contracts (serial).
void BruteForceIntersect(std::span<const MeshSoA* const> meshes, const RayBatch& rays,
                         HitBatch* hits);
void BruteForceOccluded(std::span<const MeshSoA* const> meshes, const RayBatch& rays,
                        std::vector<uint8_t>* occluded);

}  // namespace lanes
