#include "render/scene.h"

#include <algorithm>
#include <cmath>

#include "render/integrator.h"

namespace lanes {

Scene::Scene() = default;
Scene::~Scene() = default;
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;

void Scene::BuildAccel() {
  std::vector<const MeshSoA*> list;
  BBox bounds;
  for (const MeshSoA& m : meshes) {
    list.push_back(&m);
    bounds.Extend(m.Bounds());
  }
  scale_ = bounds.Empty() ? 1.0f : std::max(Length(bounds.Extent()), 1e-30f);
  accel.emplace(Accel::Build(list));
  lights = LightSet::Build(emitters, meshes, bounds);
  if (integrator) integrator->Preprocess(*this);
}

SurfacePoint Scene::Surface(uint32_t prim, float u, float v) const {
  // The mesh whose triangle range contains prim.
  const uint32_t mesh_index =
      uint32_t(std::upper_bound(triangle_offsets.begin(), triangle_offsets.end(), prim) -
               triangle_offsets.begin()) - 1;
  const MeshSoA& m = meshes[mesh_index];
  const uint32_t t = prim - triangle_offsets[mesh_index];
  const uint32_t a = m.i0[t], b = m.i1[t], c = m.i2[t];
  const float w = 1.0f - u - v;
  const Vec3 p0 = m.Position(a), p1 = m.Position(b), p2 = m.Position(c);
  SurfacePoint s;
  s.mesh = mesh_index;
  s.p = p0 * w + p1 * u + p2 * v;
  s.ng = Normalize(Cross(p1 - p0, p2 - p0));
  if (m.HasNormals()) {
    Vec3 n = m.Normal(a) * w + m.Normal(b) * u + m.Normal(c) * v;
    float len = Length(n);
    s.ns = len > 0 ? n / len : s.ng;
  } else {
    s.ns = s.ng;
  }
  if (m.HasUvs()) s.uv = Vec2(m.u[a] * w + m.u[b] * u + m.u[c] * v, m.v[a] * w + m.v[b] * u + m.v[c] * v);
  return s;
}

float SecondaryRayEpsilon(Vec3 p, float scene_scale) {
  // The |p| term covers the rounding of p itself; the small scene-size term covers large
  // triangles near the origin (p rounds like their vertices, not like p). A bigger scene term
  // biased direct light measurably in scenes with a huge ground plane: the offset origin sees
  // a light above it from closer than the shading point does.
  return 1e-5f * MaxComponent(Abs(p)) + 1e-6f * scene_scale;
}

Vec3 OffsetRayOrigin(const SurfacePoint& s, Vec3 direction, float scene_scale) {
  const float offset = SecondaryRayEpsilon(s.p, scene_scale);
  return s.p + s.ng * (Dot(direction, s.ng) >= 0 ? offset : -offset);
}

}  // namespace lanes
