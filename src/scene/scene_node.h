#pragma once
// The checked syntax tree of a scene file: one node per object element. The reader guarantees
// the file is well-formed Nori (known tags, right attributes, parsable values); which objects
// may nest in which, and whether a type exists, is the scene assembler's business.

#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "scene/property_list.h"

namespace lanes {

/// Which scene format a tree was read from; the assembler maps each onto lanes' objects.
enum class SceneDialect { kNori, kMitsuba3 };

/// One object element of a scene file: <scene>, <mesh>, <bsdf>, <emitter>, <camera>,
/// <integrator>, <sampler>, <rfilter>, <test>, <medium>, <phase>, and lanes' <texture>.
struct SceneNode {
  /// Element name, e.g. "mesh".
  std::string tag;
  /// The type attribute ("scene" for <scene> without one).
  std::string type;
  /// The name attribute: the parameter of its parent the object feeds (e.g. "albedo" for a
  /// Nori <texture>, "reflectance" or "bsdf" in Mitsuba 3); empty when absent.
  std::string name;
  /// Mitsuba 3's id attribute (what <ref id> names); empty when absent. A node copied for a
  /// <ref> keeps its id, so that the assembler can build a shared object (a shapegroup) once.
  std::string id;
  SceneDialect dialect = SceneDialect::kNori;
  /// Location of the element's start tag (its '<').
  SourceLocation location;
  /// The property elements directly inside this one.
  PropertyList properties;
  /// Nested objects, in document order.
  std::vector<std::unique_ptr<SceneNode>> children;
  /// Directory of the scene file, for resolving relative file names; "." when the file name
  /// has no directory part, so that joining with '/' always gives a usable path.
  std::string base_directory;
};

}  // namespace lanes
