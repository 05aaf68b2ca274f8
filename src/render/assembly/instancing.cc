#include "render/assembly/instancing.h"

#include <algorithm>
#include <cmath>

#include "accel/leaf_triangles.h"
#include "core/error.h"

namespace lanes {
namespace {

uint64_t GroupObjects(const Scene& scene) {
  uint64_t n = 0;
  for (const InstanceGroup& g : scene.groups) n += g.meshes.size() + g.shapes.size();
  return n;
}

/// The instance whose prim range holds global prim, and prim's id within its group.
struct InstancePrim {
  const Instance* instance;
  const InstanceGroup* group;
  uint32_t prim;
};
InstancePrim FindInstancePrim(const Scene& scene, uint32_t prim) {
  const std::vector<uint32_t>& first = scene.instance_prims;
  const size_t i = size_t(std::upper_bound(first.begin(), first.end(), prim) - first.begin()) - 1;
  const Instance& instance = scene.instances[i];
  return {&instance, &scene.groups[instance.group], prim - first[i]};
}

/// Whether the shading normal of group prim `prim` is its geometric one (a triangle of a mesh
/// without vertex normals, or a cylinder's), which a mirroring to_world turns with it.
bool ShadingNormalIsGeometric(const InstanceGroup& g, uint32_t prim) {
  if (prim >= g.TriangleCount()) return g.shapes[prim - g.TriangleCount()].kind == ShapeKind::kCylinder;
  const std::vector<uint32_t>& first = g.triangle_offsets;
  const size_t mesh = size_t(std::upper_bound(first.begin(), first.end(), prim) - first.begin()) - 1;
  return !g.meshes[mesh].HasNormals();
}

}  // namespace

uint32_t AddGroupMesh(InstanceGroup* group, MeshSoA mesh, Bsdf bsdf) {
  InsertMeshBsdf(group->meshes.size(), std::move(bsdf), &group->bsdfs);
  group->meshes.push_back(std::move(mesh));
  return uint32_t(group->meshes.size() - 1);
}

uint32_t AddGroupShape(InstanceGroup* group, AnalyticShape shape, Bsdf bsdf) {
  group->shapes.push_back(std::move(shape));
  group->bsdfs.push_back(std::move(bsdf));
  return uint32_t(group->meshes.size() + group->shapes.size() - 1);
}

uint32_t AddInstanceGroup(Scene* scene, InstanceGroup group) {
  scene->groups.push_back(std::move(group));
  return uint32_t(scene->groups.size() - 1);
}

void AddInstance(Scene* scene, uint32_t group, const Transform& to_world) {
  if (group >= scene->groups.size())
    throw Error("an instance names group " + std::to_string(group) + " of " + std::to_string(scene->groups.size()));
  const Matrix4& m = to_world.matrix();
  if (m(3, 0) != 0 || m(3, 1) != 0 || m(3, 2) != 0 || m(3, 3) != 1)
    throw Error("an instance's to_world must be affine (last row 0 0 0 1)");
  Transform check;
  if (!Transform::FromMatrix(to_world.inverse_matrix(), &check))
    throw Error("an instance's to_world is not invertible");
  scene->instances.push_back({group, to_world, m.LinearDeterminant() < 0});
}

void BuildGroups(Scene* scene, std::vector<Accel>* group_accels, std::vector<BBox>* group_bounds) {
  const uint64_t appended = GroupObjects(*scene);
  const size_t plain = scene->meshes.size() + scene->shapes.size();
  if (appended > 0 && scene->bsdfs.size() == plain + appended) scene->bsdfs.resize(plain);
  for (InstanceGroup& g : scene->groups) {
    if (g.bsdfs.size() != g.meshes.size() + g.shapes.size())
      throw Error("group '" + g.id + "' has " + std::to_string(g.bsdfs.size()) + " BSDFs for " +
                  std::to_string(g.meshes.size() + g.shapes.size()) +
                  " objects (one each: use AddGroupMesh and AddGroupShape)");
    std::vector<const MeshSoA*> list;
    BBox bounds;
    for (const MeshSoA& m : g.meshes) {
      list.push_back(&m);
      bounds.Extend(m.Bounds());
    }
    for (const AnalyticShape& shape : g.shapes) bounds.Extend(shape.Bounds());
    g.triangle_offsets = MeshTriangleOffsets(list);
    group_accels->push_back(Accel::Build(list, g.shapes));
    group_bounds->push_back(bounds);
  }
}

void NumberInstances(Scene* scene) {
  uint64_t object = scene->bsdfs.size();
  for (InstanceGroup& g : scene->groups) {
    g.first_object = uint32_t(object);
    object += g.bsdfs.size();
    scene->bsdfs.insert(scene->bsdfs.end(), g.bsdfs.begin(), g.bsdfs.end());
  }
  scene->instance_prims.clear();
  uint64_t prim = scene->TriangleCount() + scene->shapes.size();
  for (const Instance& instance : scene->instances) {
    scene->instance_prims.push_back(uint32_t(prim));
    prim += scene->groups[instance.group].PrimCount();
    // Global ids are uint32_t and kInvalidPrim must stay free.
    if (prim >= 0xFFFFFFFFull) throw Error("too many instanced primitives for 32-bit ids");
  }
  scene->instance_prims.push_back(uint32_t(prim));
}

SurfacePoint InstancedSurface(const Scene& scene, uint32_t prim, float u, float v) {
  const InstancePrim found = FindInstancePrim(scene, prim);
  const InstanceGroup& g = *found.group;
  const Transform& to_world = found.instance->to_world;
  SurfacePoint s = ObjectSurface(g.meshes, g.triangle_offsets, g.shapes, found.prim, u, v);
  s.p = to_world.ApplyPoint(s.p);
  s.dp_du = to_world.ApplyVector(s.dp_du);
  s.dp_dv = to_world.ApplyVector(s.dp_dv);
  // Normals through the inverse transpose, then as the same object loaded through the
  // composed to_world (FinishMesh, AnalyticShape) would have them. A triangle's ng follows
  // its transformed winding (cross(M a, M b) = det(M) M^-T cross(a, b)), so a mirroring
  // transform turns it, and so does a cylinder's dp/du x dp/dv; ns turns with ng where it is
  // ng. Vertex normals, the sphere's and the disk's go through the inverse transpose alone.
  s.ng = Normalize(to_world.ApplyNormal(s.ng));
  s.ns = Normalize(to_world.ApplyNormal(s.ns));
  if (found.instance->mirrors) {
    if (found.prim < g.TriangleCount() || ShadingNormalIsGeometric(g, found.prim)) s.ng = -s.ng;
    if (ShadingNormalIsGeometric(g, found.prim)) s.ns = -s.ns;
  }
  s.mesh += g.first_object;
  return s;
}

Vec3 InstancedShadingNormal(const Scene& scene, uint32_t prim, float u, float v) {
  const InstancePrim found = FindInstancePrim(scene, prim);
  const InstanceGroup& g = *found.group;
  const Transform& to_world = found.instance->to_world;
  const Vec3 ns =
      Normalize(to_world.ApplyNormal(ObjectShadingNormal(g.meshes, g.triangle_offsets, g.shapes, found.prim, u, v)));
  return found.instance->mirrors && ShadingNormalIsGeometric(g, found.prim) ? -ns : ns;
}

}  // namespace lanes
