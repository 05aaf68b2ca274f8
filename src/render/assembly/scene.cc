#include "render/assembly/scene.h"

#include "core/frame.h"

#include <algorithm>
#include <cmath>

#include "accel/leaf_triangles.h"
#include "core/error.h"
#include "core/frame.h"
#include "render/assembly/instancing.h"
#include "render/integrators/integrator.h"

namespace lanes {

Scene::Scene() = default;
Scene::~Scene() = default;
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;

void Scene::BuildAccel(const RankGroup& ranks) {
  // Groups: their trees, and the instances' prim ids (after every shape's). Drops the group
  // BSDFs an earlier call appended, so that the check below sees the plain objects' alone.
  std::vector<Accel> group_accels;
  std::vector<BBox> group_bounds;
  BuildGroups(this, &group_accels, &group_bounds);
  std::vector<const MeshSoA*> list;
  BBox bounds;
  for (const MeshSoA& m : meshes) {
    list.push_back(&m);
    bounds.Extend(m.Bounds());
  }
  for (const AnalyticShape& shape : shapes) bounds.Extend(shape.Bounds());
  if (!shapes.empty()) {
    if (bsdfs.size() != meshes.size() + shapes.size()) {
      throw Error("the scene has " + std::to_string(bsdfs.size()) + " BSDFs for " +
                  std::to_string(meshes.size()) + " meshes and " + std::to_string(shapes.size()) +
                  " shapes (one each: use AddMesh and AddAnalyticShape)");
    }
  }
  // The triangles' global ids, from the meshes as they are now.
  triangle_offsets = MeshTriangleOffsets(list);
  NumberInstances(this);
  for (const Instance& instance : instances) bounds.Extend(TransformBox(group_bounds[instance.group], instance.to_world));
  scale_ = bounds.Empty() ? 1.0f : std::max(Length(bounds.Extent()), 1e-30f);
  accel.emplace(Accel::Build(list, shapes));
  if (!instances.empty()) {
    std::vector<AccelInstance> placed;
    for (size_t i = 0; i < instances.size(); ++i)
      placed.push_back({instances[i].group, instances[i].to_world, instance_prims[i]});
    accel->SetInstances(std::move(group_accels), group_bounds, std::move(placed));
  }
  lights = LightSet::Build(emitters, meshes, bounds, shapes);
  if (integrator) integrator->Preprocess(*this, ranks);
}

namespace {

/// The mesh whose triangle range contains global prim, and prim's index within it.
struct MeshTriangle {
  uint32_t mesh, triangle;
};
MeshTriangle FindTriangle(const std::vector<uint32_t>& triangle_offsets, uint32_t prim) {
  // One mesh is the common case and needs no search.
  const uint32_t mesh =
      triangle_offsets.size() <= 2
          ? 0
          : uint32_t(std::upper_bound(triangle_offsets.begin(), triangle_offsets.end(), prim) -
                     triangle_offsets.begin()) - 1;
  return {mesh, prim - triangle_offsets[mesh]};
}

Vec3 GeometricNormal(Vec3 p0, Vec3 p1, Vec3 p2) { return Normalize(Cross(p1 - p0, p2 - p0)); }

/// The interpolated vertex normal, or ng (computed only then) where there is none.
template <typename GeometricNormalFn>
Vec3 InterpolatedNormal(const MeshSoA& m, uint32_t a, uint32_t b, uint32_t c, float u, float v,
                        GeometricNormalFn&& ng) {
  if (!m.HasNormals()) return ng();
  const float w = 1.0f - u - v;
  const Vec3 n = m.Normal(a) * w + m.Normal(b) * u + m.Normal(c) * v;
  const float len = Length(n);
  return len > 0 ? n / len : ng();
}

/// Mitsuba 3's dp/du, dp/dv of a triangle (Mesh::compute_surface_interaction): solved from
/// the position and uv deltas, p1 − p0 = du0·dp/du + dv0·dp/dv and likewise for p2 − p0;
/// without uv, or where the uv triangle is degenerate, the orthonormal axes about ng.
void TrianglePartials(const MeshSoA& m, uint32_t a, uint32_t b, uint32_t c, Vec3 ng, Vec3* dp_du, Vec3* dp_dv) {
  const Frame axes(ng);
  *dp_du = axes.s;
  *dp_dv = axes.t;
  if (!m.HasUvs()) return;
  const Vec3 dp0 = m.Position(b) - m.Position(a), dp1 = m.Position(c) - m.Position(a);
  const Vec2 duv0(m.u[b] - m.u[a], m.v[b] - m.v[a]), duv1(m.u[c] - m.u[a], m.v[c] - m.v[a]);
  const float det = duv0.x * duv1.y - duv0.y * duv1.x;
  if (det == 0) return;
  const float inv_det = 1.0f / det;
  *dp_du = (dp0 * duv1.y - dp1 * duv0.y) * inv_det;
  *dp_dv = (dp1 * duv0.x - dp0 * duv1.x) * inv_det;
}

}  // namespace

SurfacePoint ObjectSurface(std::span<const MeshSoA> meshes, const std::vector<uint32_t>& triangle_offsets,
                           std::span<const AnalyticShape> shapes, uint32_t prim, float u, float v) {
  const uint32_t triangles = triangle_offsets.empty() ? 0 : triangle_offsets.back();
  if (prim >= triangles) {
    const uint32_t k = prim - triangles;
    const ShapeSurface surface = shapes[k].SurfaceAt(u, v);
    SurfacePoint s;
    s.p = surface.p;
    s.ng = s.ns = surface.n;
    s.dp_du = surface.dp_du;
    s.dp_dv = -surface.dp_dv;  // lanes' v = 1 − Mitsuba's (below)
    // Mitsuba's uv puts v = 0 at an image's top row, lanes' textures at the bottom row
    // (render/materials/texture.h), as the Mitsuba assembler flips its meshes' v.
    s.uv = Vec2(surface.uv.x, 1.0f - surface.uv.y);
    s.mesh = uint32_t(meshes.size()) + k;
    return s;
  }
  const MeshTriangle found = FindTriangle(triangle_offsets, prim);
  const MeshSoA& m = meshes[found.mesh];
  const uint32_t t = found.triangle;
  const uint32_t a = m.i0[t], b = m.i1[t], c = m.i2[t];
  const float w = 1.0f - u - v;
  const Vec3 p0 = m.Position(a), p1 = m.Position(b), p2 = m.Position(c);
  SurfacePoint s;
  s.mesh = found.mesh;
  s.triangle = t;
  s.bary = Vec2(u, v);
  s.p = p0 * w + p1 * u + p2 * v;
  s.ng = GeometricNormal(p0, p1, p2);
  s.ns = InterpolatedNormal(m, a, b, c, u, v, [&s] { return s.ng; });
  if (m.HasUvs()) s.uv = Vec2(m.u[a] * w + m.u[b] * u + m.u[c] * v, m.v[a] * w + m.v[b] * u + m.v[c] * v);
  TrianglePartials(m, a, b, c, s.ng, &s.dp_du, &s.dp_dv);
  return s;
}

Vec3 ObjectShadingNormal(std::span<const MeshSoA> meshes, const std::vector<uint32_t>& triangle_offsets,
                         std::span<const AnalyticShape> shapes, uint32_t prim, float u, float v) {
  const uint32_t triangles = triangle_offsets.empty() ? 0 : triangle_offsets.back();
  if (prim >= triangles) return shapes[prim - triangles].SurfaceAt(u, v).n;
  const MeshTriangle found = FindTriangle(triangle_offsets, prim);
  const MeshSoA& m = meshes[found.mesh];
  const uint32_t t = found.triangle;
  const uint32_t a = m.i0[t], b = m.i1[t], c = m.i2[t];
  return InterpolatedNormal(m, a, b, c, u, v,
                            [&] { return GeometricNormal(m.Position(a), m.Position(b), m.Position(c)); });
}

SurfacePoint Scene::Surface(uint32_t prim, float u, float v) const {
  if (prim >= TriangleCount() + shapes.size()) return InstancedSurface(*this, prim, u, v);
  return ObjectSurface(meshes, triangle_offsets, shapes, prim, u, v);
}

Vec3 Scene::ShadingNormal(uint32_t prim, float u, float v) const {
  if (prim >= TriangleCount() + shapes.size()) return InstancedShadingNormal(*this, prim, u, v);
  return ObjectShadingNormal(meshes, triangle_offsets, shapes, prim, u, v);
}

void InsertMeshBsdf(size_t mesh_index, Bsdf bsdf, std::vector<Bsdf>* bsdfs) {
  bsdfs->insert(bsdfs->begin() + std::min(mesh_index, bsdfs->size()), std::move(bsdf));
}

uint32_t AddMesh(Scene* scene, MeshSoA mesh, Bsdf bsdf) {
  InsertMeshBsdf(scene->meshes.size(), std::move(bsdf), &scene->bsdfs);
  scene->meshes.push_back(std::move(mesh));
  return uint32_t(scene->meshes.size() - 1);
}

uint32_t AddAnalyticShape(Scene* scene, AnalyticShape shape, Bsdf bsdf) {
  const uint32_t index = uint32_t(scene->shapes.size());
  scene->shapes.push_back(std::move(shape));
  scene->bsdfs.push_back(std::move(bsdf));
  return index;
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
