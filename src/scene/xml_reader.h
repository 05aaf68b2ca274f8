#pragma once
// Reads a Nori scene file into a tree of SceneNodes, checking everything that can be checked
// without knowing the object types: well-formed XML, known element names, exactly the expected
// attributes, parsable values, sound transform operations. Every problem is reported as an
// Error naming file:line:column (1-based; columns count characters, not bytes) and saying what
// was expected. Which objects may nest where, and which types exist, is left to the assembler.

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

#include "scene/mitsuba_reader.h"
#include "scene/scene_node.h"

namespace lanes {

/// Scene files larger than this are refused before reading: no real scene comes near it (the
/// geometry lives in separate mesh files), so a bigger file is a mistake, such as passing a mesh.
inline constexpr size_t kMaxSceneFileBytes = size_t{256} << 20;

/// Reads and checks a scene file, Nori's or Mitsuba 3's (told apart by the root's version
/// attribute, which only Mitsuba's scenes have; see scene/mitsuba_reader.h). `defines` are the
/// command line's -D values, which only Mitsuba scenes use. Throws lanes::Error naming
/// file:line:column on any problem.
std::unique_ptr<SceneNode> ReadSceneFile(const std::string& path, const SceneDefines& defines = {});

/// Same, from text in memory; `path` is used for messages and base_directory.
std::unique_ptr<SceneNode> ParseSceneText(std::string_view text, const std::string& path,
                                          const SceneDefines& defines = {});

/// The bytes of a scene file, after the checks every scene file gets (exists, regular, at most
/// kMaxSceneFileBytes), reported to the input recorder.
std::string ReadSceneFileText(const std::string& path);

/// Whether `tag` names an object element (scene, mesh, bsdf, ...).
bool IsObjectTag(std::string_view tag);
/// Whether `tag` names a property element (boolean, integer, ..., transform).
bool IsPropertyTag(std::string_view tag);

}  // namespace lanes
