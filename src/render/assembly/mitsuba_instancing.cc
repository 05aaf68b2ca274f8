// Mitsuba 3's shapegroup and instance shapes: a group's shapes built once, in the group's
// space, and placed by each instance's to_world (a two-level BVH, render/assembly/instancing.h).
#include "core/error.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/instancing.h"
#include "render/assembly/mitsuba_families.h"

namespace lanes {
namespace {

/// The index of the group `node` (a shapegroup) declares, building it the first time its id
/// is seen: the reader hands each instance a copy of the declaration, with its id, so the
/// copies map back to one group (one copy of the geometry).
uint32_t GroupOf(const SceneNode& node, Scene* scene) {
  if (node.id.empty()) throw Error(node.location, "a shapegroup needs an id for its instances to <ref>");
  for (size_t g = 0; g < scene->groups.size(); ++g)
    if (scene->groups[g].id == node.id) return uint32_t(g);
  CheckChildren(node, {{"shape", 1 << 30}});
  InstanceGroup group;
  group.id = node.id;
  for (const auto& child : node.children) {
    if (child->type == "shapegroup" || child->type == "instance")
      throw Error(child->location, "a " + child->type + " cannot be inside a shapegroup");
    MitsubaShapeParts parts = ReadMitsubaShape(*child);
    // Mitsuba 3 does not support emitters in shapegroups either.
    if (parts.emitter) throw Error(child->location, "a shape in a shapegroup cannot carry an emitter");
    if (parts.shape) {
      AddGroupShape(&group, std::move(*parts.shape), std::move(parts.bsdf));
    } else {
      AddGroupMesh(&group, std::move(*parts.mesh), std::move(parts.bsdf));
    }
  }
  RejectUnread(node);
  return AddInstanceGroup(scene, std::move(group));
}

}  // namespace

void LoadMitsubaInstancing(const SceneNode& node, Scene* scene) {
  if (node.type == "shapegroup") {
    GroupOf(node, scene);  // renders nothing by itself
    return;
  }
  CheckChildren(node, {{"shape", 1}});
  const Transform to_world = CheckedTransform(node.properties, "to_world");
  RejectUnread(node);
  if (node.children.empty() || node.children[0]->type != "shapegroup")
    throw Error(node.location, "an instance needs a <ref> to a shapegroup");
  const uint32_t group = GroupOf(*node.children[0], scene);
  try {
    AddInstance(scene, group, to_world);
  } catch (const Error& e) {
    throw Error(node.location, e.what());
  }
}

}  // namespace lanes
