#include "accel/primitive_bounds.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include "core/error.h"

namespace lanes {

void ComputePrimitiveBounds(std::span<const MeshSoA* const> meshes,
                            std::span<const uint32_t> offsets, TreeVector<BBox>* boxes,
                            TreeVector<Vec3>* centroids) {
  boxes->resize(offsets.back());
  centroids->resize(offsets.back());
  for (size_t k = 0; k < meshes.size(); ++k) {
    const MeshSoA& mesh = *meshes[k];
    const uint32_t vertex_count = uint32_t(mesh.VertexCount());
    BBox* box_out = boxes->data() + offsets[k];
    Vec3* centroid_out = centroids->data() + offsets[k];
    tbb::parallel_for(tbb::blocked_range<size_t>(0, mesh.TriangleCount(), 8 * 1024),
                      [&](const tbb::blocked_range<size_t>& r) {
                        for (size_t i = r.begin(); i < r.end(); ++i) {
                          const uint32_t ia = mesh.i0[i], ib = mesh.i1[i], ic = mesh.i2[i];
                          LANES_CHECK(ia < vertex_count && ib < vertex_count && ic < vertex_count);
                          const Vec3 a = mesh.Position(ia), b = mesh.Position(ib),
                                     c = mesh.Position(ic);
                          BBox box;
                          Vec3 centroid(0.0f);
                          // A triangle with a non-finite corner can never be hit (the triangle test
                          // turns it into NaN); an empty box keeps it from poisoning the bounds of
                          // its node.
                          if (IsFinite(a) && IsFinite(b) && IsFinite(c)) {
                            box.Extend(a);
                            box.Extend(b);
                            box.Extend(c);
                            // Scaled before summing so corners near FLT_MAX do not overflow.
                            constexpr float kThird = 1.0f / 3.0f;
                            centroid = a * kThird + b * kThird + c * kThird;
                          }
                          box_out[i] = box;
                          centroid_out[i] = centroid;
                        }
                      });
  }
}

void AppendShapeBounds(std::span<const AnalyticShape> shapes, TreeVector<BBox>* boxes,
                       TreeVector<Vec3>* centroids) {
  for (const AnalyticShape& shape : shapes) {
    const BBox box = shape.Bounds();
    boxes->push_back(box);
    centroids->push_back(box.Center());
  }
}

}  // namespace lanes
