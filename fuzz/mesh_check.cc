// CheckLoadedMesh: the checks every mesh fuzz target makes of a mesh its loader accepted.

#include <vector>

#include "core/bbox.h"
#include "core/error.h"
#include "fuzz/mesh_check.h"
#include "fuzz/reference_check.h"

namespace lanes::fuzz {
namespace {

// Brute force is quadratic in work: keep the traced meshes small so a run stays fast.
constexpr size_t kMaxTracedTriangles = 512;

/// Rays from the corners and face centres of a box around the mesh towards its centre and
/// corners: deterministic, and they reach wherever the fuzzer put the triangles.
RayBatch RaysThrough(const BBox& b) {
  const Vec3 c = (b.min + b.max) * 0.5f, e = b.max - b.min;
  std::vector<Ray> rays;
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z);
    const Vec3 from = c + (corner - c) * 2.0f;
    rays.push_back({from, c - from});
    rays.push_back({c, corner - c});
  }
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 from = c;
    from[axis] = b.min[axis] - e[axis] - 1.0f;
    Vec3 d(0.0f);
    d[axis] = 1.0f;
    rays.push_back({from, d});
  }
  RayBatch batch;
  batch.Resize(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) batch.Set(i, rays[i]);
  return batch;
}

}  // namespace

void CheckLoadedMesh(const MeshSoA& mesh) {
  LANES_CHECK(mesh.TriangleCount() > 0);
  LANES_CHECK(mesh.source_triangle.size() == mesh.TriangleCount());
  LANES_CHECK(mesh.py.size() == mesh.VertexCount() && mesh.pz.size() == mesh.VertexCount());
  LANES_CHECK(!mesh.HasNormals() || (mesh.nx.size() == mesh.VertexCount() && mesh.ny.size() == mesh.VertexCount() &&
                                     mesh.nz.size() == mesh.VertexCount()));
  LANES_CHECK(!mesh.HasUvs() || (mesh.u.size() == mesh.VertexCount() && mesh.v.size() == mesh.VertexCount()));
  for (size_t t = 0; t < mesh.TriangleCount(); ++t)
    LANES_CHECK(mesh.i0[t] < mesh.VertexCount() && mesh.i1[t] < mesh.VertexCount() &&
                mesh.i2[t] < mesh.VertexCount());
  if (mesh.TriangleCount() > kMaxTracedTriangles) return;
  const MeshSoA* meshes[] = {&mesh};
  CheckAgainstBruteForce(meshes, RaysThrough(mesh.Bounds()));
}

}  // namespace lanes::fuzz
