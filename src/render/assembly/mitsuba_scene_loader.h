#pragma once
// Turns a Mitsuba 3 scene tree (scene/mitsuba_reader.h) into a Scene: Mitsuba's plugins and
// parameter names, defaults and conventions mapped onto lanes' objects. A plugin or parameter
// lanes does not implement is an error at its file:line, never silently dropped: an image
// that quietly differs from Mitsuba's is worse than none.

#include <string>

#include "render/assembly/scene.h"

namespace lanes {

struct SceneNode;

/// Assembles a tree whose root is a Mitsuba 3 <scene>. Throws Error naming file:line:column.
Scene AssembleMitsubaScene(const SceneNode& root, const std::string& path);

}  // namespace lanes
