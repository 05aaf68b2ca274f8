#pragma once
// What the builder sees of triangles: one box and one centroid each.

#include <cstdint>
#include <span>

#include "accel/bvh2.h"
#include "core/bbox.h"
#include "geometry/analytic_shape.h"
#include "geometry/mesh_soa.h"

namespace lanes {

/// Per-triangle bounds and centroids of `meshes` at their global indices (`offsets` from
/// MeshTriangleOffsets), one parallel loop per mesh. A triangle with a non-finite corner gets
/// an empty box and centroid 0, so it can never poison its node's bounds.
void ComputePrimitiveBounds(std::span<const MeshSoA* const> meshes, std::span<const uint32_t> offsets,
                            TreeVector<BBox>* boxes, TreeVector<Vec3>* centroids);

/// Appends the boxes (AnalyticShape::Bounds) and box centres of `shapes`, in order, after
/// whatever `boxes` and `centroids` already hold (the triangles: shapes take the global ids
/// after them).
void AppendShapeBounds(std::span<const AnalyticShape> shapes, TreeVector<BBox>* boxes,
                       TreeVector<Vec3>* centroids);

}  // namespace lanes
