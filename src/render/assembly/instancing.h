#pragma once
// Instanced groups (Mitsuba 3's shapegroup and instance): filling them, numbering their
// primitives and objects, and their surfaces seen through an instance's to_world.

#include <cstdint>
#include <span>
#include <vector>

#include "render/assembly/scene.h"

namespace lanes {

/// Appends `mesh` (in the group's space) with its BSDF to `group`; returns its object index
/// within the group (meshes come before shapes, whatever the call order).
uint32_t AddGroupMesh(InstanceGroup* group, MeshSoA mesh, Bsdf bsdf);
/// Appends analytic shape `shape` (to_world = into the group's space) with its BSDF.
uint32_t AddGroupShape(InstanceGroup* group, AnalyticShape shape, Bsdf bsdf);
/// Appends `group` to scene->groups; returns its index.
uint32_t AddInstanceGroup(Scene* scene, InstanceGroup group);
/// Places group `group` (an index into scene->groups) through `to_world`. Throws Error for
/// an unknown group or a to_world that is not affine or not invertible.
void AddInstance(Scene* scene, uint32_t group, const Transform& to_world);

// For Scene::BuildAccel:
/// Drops the group BSDFs an earlier call appended to scene->bsdfs, sets each group's
/// triangle_offsets and builds its tree (group_accels) and object-space box (group_bounds).
void BuildGroups(Scene* scene, std::vector<Accel>* group_accels, std::vector<BBox>* group_bounds);
/// Once scene->triangle_offsets is set: appends the groups' BSDFs to scene->bsdfs, sets
/// first_object, and numbers the instances' prims (instance_prims). Throws Error when the ids
/// do not fit 32 bits.
void NumberInstances(Scene* scene);

/// The surface of prim among `meshes` (with their first prims) then `shapes`, as
/// Scene::Surface defines it; SurfacePoint::mesh is the object's index among them.
SurfacePoint ObjectSurface(std::span<const MeshSoA> meshes, const std::vector<uint32_t>& triangle_offsets,
                           std::span<const AnalyticShape> shapes, uint32_t prim, float u, float v);
/// ObjectSurface(...).ns alone, bit for bit.
Vec3 ObjectShadingNormal(std::span<const MeshSoA> meshes, const std::vector<uint32_t>& triangle_offsets,
                         std::span<const AnalyticShape> shapes, uint32_t prim, float u, float v);
/// Scene::Surface and ShadingNormal for an instance's prim (>= the scene's own prims).
SurfacePoint InstancedSurface(const Scene& scene, uint32_t prim, float u, float v);
Vec3 InstancedShadingNormal(const Scene& scene, uint32_t prim, float u, float v);

}  // namespace lanes
