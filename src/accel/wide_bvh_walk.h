#pragma once
// A scalar walk of a wide BVH that counts what it visits: the work a tree asks of a
// single-ray traversal (nodes, leaves, triangles per ray), measured without timing, so two
// trees or ray sets can be compared on a noisy machine. It visits in the single-ray
// kernel's order (closest hit: hit children in the node's order for the ray's octant,
// nearest first, as the kernels whose node fills one vector go; pending children the best
// hit has passed are skipped), with the scalar reference's box and triangle tests, so its
// hits are the reference's too.

#include <cstdint>

#include "accel/accel.h"
#include "accel/bvh_traversal.h"
#include "core/ray_batch.h"
#include "accel/wide_bvh.h"

namespace lanes {

/// Closest hit of `ray` in `bvh` (the reference's tie-break: lowest prim at equal t), adding
/// what the walk visited to `counts`. An invalid ray (see PrepareRay) misses and counts nothing.
TriangleHit WalkClosest(const WideBvh& bvh, const Ray& ray, WalkCounts* counts);

/// Whether anything is hit in [tnear, tfar]; the walk stops at the first hit, taking hit
/// children from the highest slot down as the any-hit kernel goes.
bool WalkAny(const WideBvh& bvh, const Ray& ray, WalkCounts* counts);

}  // namespace lanes
