#pragma once
// Checks both scene dialects' assemblers make on a parsed object: which children it may have,
// parameters nobody read, unknown types, invertible transforms, ranges.

#include <initializer_list>
#include <utility>

#include "core/transform.h"
#include "render/assembly/scene.h"
#include "scene/scene_node.h"

namespace lanes {

/// Throws unless node's child objects are all of the allowed tags, at most max_count of each.
void CheckChildren(const SceneNode& node, std::initializer_list<std::pair<const char*, int>> allowed);

/// Warns for each property of node that nothing read (usually a misspelt name).
void WarnUnread(const SceneNode& node);

/// Throws "unknown <tag> type 'x' (expected ...)" at node.
[[noreturn]] void UnknownType(const SceneNode& node, const char* expected);

/// The transform property `name`, identity when absent; throws if it is not invertible.
Transform CheckedTransform(const PropertyList& props, const char* name);

/// A float property in (0, max_value], `def` when absent.
float PositiveFloat(const PropertyList& props, const char* name, float def, float max_value);

/// Sets scene->triangle_offsets from its meshes; throws (at `where`) past 2^32 triangles.
void IndexTriangles(const SourceLocation& where, Scene* scene);

}  // namespace lanes
