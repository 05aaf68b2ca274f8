#pragma once
// Reads a Mitsuba 3 scene file (<scene version="3.x">) into the same SceneNode tree the Nori
// reader makes, with Mitsuba's element names kept (shape, sensor, film, ...), dialect
// kMitsuba3, and the file-level constructs resolved here so that the assembler never sees
// them:
// - <default name value> and $name substitution in every attribute value (the command line's
//   -D name=value wins over a default);
// - <ref id> (a copy of the object declared earlier with that id), <alias id as>;
// - <include filename> (the included scene's objects join the including element; a file
//   that includes itself, directly or not, is an error);
// - <path value> (more directories to find relative file names in), and every string
//   property named "filename" resolved to a path against the including file's directory and
//   those directories;
// - <rgb>, <spectrum> (constant, or wavelength:value pairs reduced to linear sRGB) as colors;
// - <transform> operations: translate, rotate, scale, matrix (4x4 or 3x3), lookat.
// Errors name file:line:column. Mitsuba's own rules are the reference (its documentation's
// "Scene file format" chapter, and src/core/xml.cpp where the documentation is silent).

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "scene/scene_node.h"

namespace lanes {

/// Parameter values given on the command line (-D name=value), in order; a later one wins.
using SceneDefines = std::vector<std::pair<std::string, std::string>>;

/// Whether text's root element is a <scene> with a version attribute (Mitsuba's scenes carry
/// one, Nori's never do). Cheap; does not validate anything else.
bool IsMitsubaSceneText(std::string_view text);

/// Reads a Mitsuba 3 scene from text in memory; `path` names it in messages and sets the
/// directory relative files are found in. Throws Error naming file:line:column.
std::unique_ptr<SceneNode> ParseMitsubaText(std::string_view text, const std::string& path,
                                            const SceneDefines& defines = {});

}  // namespace lanes
