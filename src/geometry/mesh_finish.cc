#include "geometry/mesh_finish.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "geometry/obj_loader.h"

namespace lanes {

bool IsZeroArea(Vec3 a, Vec3 b, Vec3 c) {
  double e1[3] = {double(b.x) - a.x, double(b.y) - a.y, double(b.z) - a.z};
  double e2[3] = {double(c.x) - a.x, double(c.y) - a.y, double(c.z) - a.z};
  double nx = e1[1] * e2[2] - e1[2] * e2[1];
  double ny = e1[2] * e2[0] - e1[0] * e2[2];
  double nz = e1[0] * e2[1] - e1[1] * e2[0];
  return nx == 0 && ny == 0 && nz == 0;
}

void FinishMesh(const Transform& to_world, MeshSoA* mesh) {
  MeshSoA& m = *mesh;
  const size_t vertex_count = m.VertexCount();
  const bool normals = m.HasNormals();
  std::atomic<bool> non_finite{false}, too_far{false}, zero_normal{false};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, vertex_count, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      const Vec3 w = to_world.ApplyPoint(m.Position(uint32_t(i)));
      if (!IsFinite(w)) non_finite = true;
      else if (std::max({std::fabs(w.x), std::fabs(w.y), std::fabs(w.z)}) > kMaxWorldCoordinate) too_far = true;
      m.px[i] = w.x; m.py[i] = w.y; m.pz[i] = w.z;
      if (normals) {
        Vec3 n = to_world.ApplyNormal(m.Normal(uint32_t(i)));
        const float len = Length(n);
        if (!(len > 0) || !std::isfinite(len)) zero_normal = true; else n = n / len;
        m.nx[i] = n.x; m.ny[i] = n.y; m.nz[i] = n.z;
      }
    }
  });
  if (non_finite)
    throw Error(SourceLocation{m.name}, "vertex positions are not finite after applying toWorld");
  if (too_far)
    throw Error(SourceLocation{m.name}, "vertex coordinates exceed 1e12 in magnitude after applying toWorld; "
                                        "lanes' single-precision intersection tests lose every hit that far out "
                                        "(scale the scene down)");
  if (zero_normal) {
    Warn(m.name + ": some normals have zero length; using geometric normals for the whole mesh");
    m.nx.clear(); m.ny.clear(); m.nz.clear();
  }

  // Compact in place, in file order: the kept triangles keep their source index.
  const size_t source_count = m.i0.size();
  m.source_triangle.resize(source_count);
  size_t kept = 0;
  for (size_t t = 0; t < source_count; ++t) {
    const uint32_t a = m.i0[t], b = m.i1[t], c = m.i2[t];
    if (IsZeroArea(m.Position(a), m.Position(b), m.Position(c))) {
      ++m.dropped_degenerate;
      continue;
    }
    m.i0[kept] = a; m.i1[kept] = b; m.i2[kept] = c;
    m.source_triangle[kept] = uint32_t(t);
    for (MeshAttribute& attribute : m.attributes) {
      if (!attribute.per_face) continue;
      const size_t n = attribute.channels;
      std::copy_n(attribute.values.begin() + t * n, n, attribute.values.begin() + kept * n);
    }
    ++kept;
  }
  for (auto* indices : {&m.i0, &m.i1, &m.i2, &m.source_triangle}) indices->resize(kept);
  for (MeshAttribute& attribute : m.attributes)
    if (attribute.per_face) attribute.values.resize(kept * attribute.channels);
  if (kept == 0)
    throw Error(SourceLocation{m.name}, m.dropped_degenerate > 0 ? "mesh has only zero-area triangles"
                                                                 : "mesh has no faces");
}

void ComputeVertexNormals(MeshSoA* mesh) {
  MeshSoA& m = *mesh;
  const size_t n = m.VertexCount();
  std::vector<Vec3> sum(n, Vec3(0.0f)), fallback(n, Vec3(0.0f));
  for (size_t t = 0; t < m.TriangleCount(); ++t) {
    const uint32_t idx[3] = {m.i0[t], m.i1[t], m.i2[t]};
    const Vec3 p[3] = {m.Position(idx[0]), m.Position(idx[1]), m.Position(idx[2])};
    Vec3 face = Cross(p[1] - p[0], p[2] - p[0]);
    const float length = Length(face);
    if (!(length > 0) || !std::isfinite(length)) continue;
    face = face / length;
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
      const float la = Length(a), lb = Length(b);
      if (!(la > 0) || !(lb > 0)) continue;
      const float angle = std::acos(std::clamp(Dot(a, b) / (la * lb), -1.0f, 1.0f));
      sum[idx[k]] = sum[idx[k]] + face * angle;
      if (Length(fallback[idx[k]]) == 0) fallback[idx[k]] = face;
    }
  }
  for (auto* c : {&m.nx, &m.ny, &m.nz}) c->resize(n);
  for (size_t i = 0; i < n; ++i) {
    const float length = Length(sum[i]);
    // Opposite faces cancelling (or a vertex no triangle uses): its first face's normal.
    Vec3 normal = length > 0 && std::isfinite(length) ? sum[i] / length : fallback[i];
    if (Length(normal) == 0) normal = Vec3(0.0f, 0.0f, 1.0f);
    m.nx[i] = normal.x; m.ny[i] = normal.y; m.nz[i] = normal.z;
  }
}

void ApplyMeshOptions(const MeshOptions& options, MeshSoA* mesh) {
  if (options.face_normals) {
    mesh->nx.clear(); mesh->ny.clear(); mesh->nz.clear();
  } else if (options.compute_missing_normals && !mesh->HasNormals()) {
    ComputeVertexNormals(mesh);
  }
  if (options.flip_normals) {
    std::swap(mesh->i1, mesh->i2);
    for (auto* c : {&mesh->nx, &mesh->ny, &mesh->nz})
      for (float& x : *c) x = -x;
  }
  if (options.flip_tex_coords)
    for (float& v : mesh->v) v = 1.0f - v;
}

}  // namespace lanes
