#include "render/assembly/assembly_checks.h"

#include <string>

#include "core/error.h"
#include "core/log.h"

namespace lanes {


void CheckChildren(const SceneNode& node, std::initializer_list<std::pair<const char*, int>> allowed) {
  for (const auto& child : node.children) {
    bool ok = false;
    for (const auto& [tag, max_count] : allowed) {
      if (child->tag != tag) continue;
      ok = true;
      int seen = 0;
      const SceneNode* first = nullptr;
      for (const auto& other : node.children) {
        if (other->tag != tag) continue;
        if (!first) first = other.get();
        if (++seen > max_count && other.get() == child.get())
          throw Error(child->location, "<" + node.tag + "> takes at most " + std::to_string(max_count) +
                                           " <" + tag + ">; the first one is at " + first->location.ToString());
      }
    }
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += std::string(list.empty() ? "" : ", ") + "<" + a.first + ">";
      throw Error(child->location, "<" + child->tag + "> is not allowed inside <" + node.tag + ">" +
                                       (list.empty() ? "" : " (allowed: " + list + ")"));
    }
  }
}

void WarnUnread(const SceneNode& node) {
  for (const std::string& name : node.properties.UnreadNames())
    Warn(node.properties.LocationOf(name).ToString() + ": property '" + name + "' is not used by <" +
         node.tag + " type=\"" + node.type + "\">");
}

[[noreturn]] void UnknownType(const SceneNode& node, const char* expected) {
  throw Error(node.location, "unknown " + node.tag + " type '" + node.type + "' (expected " + expected + ")");
}

Transform CheckedTransform(const PropertyList& props, const char* name) {
  if (!props.Has(name)) return Transform();
  Transform t;
  if (!Transform::FromMatrix(props.GetTransform(name), &t))
    throw Error(props.LocationOf(name), std::string("transform '") + name + "' is not invertible");
  return t;
}

float PositiveFloat(const PropertyList& props, const char* name, float def, float max_value) {
  const float v = props.GetFloat(name, def);
  if (!(v > 0) || !(v <= max_value))
    throw Error(props.Has(name) ? props.LocationOf(name) : props.object_location(),
                std::string("'") + name + "' must be in (0, " + std::to_string(max_value) + "], got " +
                    std::to_string(v));
  return v;
}

void IndexTriangles(const SourceLocation& where, Scene* scene) {
  scene->triangle_offsets.assign(1, 0);
  for (const MeshSoA& m : scene->meshes) {
    const uint64_t total = uint64_t(scene->triangle_offsets.back()) + m.TriangleCount();
    if (total >= kInvalidPrim) throw Error(where, "the scene has more than 4 billion triangles");
    scene->triangle_offsets.push_back(uint32_t(total));
  }
}

}  // namespace lanes
