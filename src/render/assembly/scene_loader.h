#pragma once
// Turns a Nori scene file into a Scene: checks which objects may appear where, applies
// Nori's defaults, loads meshes. (The XML syntax itself is src/scene's business.)

#include <string>

#include "render/assembly/scene.h"
#include "scene/mitsuba_reader.h"

namespace lanes {

struct SceneNode;

/// Reads and assembles the scene at path, Nori's or Mitsuba 3's (meshes loaded, accel not yet
/// built), with its input_hash; `defines` are -D parameters for Mitsuba scenes. Throws Error
/// naming file, line and column for anything wrong.
Scene LoadScene(const std::string& path, const SceneDefines& defines = {});
/// Assembles an already parsed tree (its root must be a <scene>, of either dialect). Leaves input_hash 0: a
/// caller that wants it holds an InputRecorder (core/input_recorder.h) across ReadSceneFile
/// and this call, as LoadScene does.
Scene AssembleScene(const SceneNode& root, const std::string& path);

// Limits that keep a typo from asking for an image or a run that cannot complete.
inline constexpr int kMaxImageSide = 32768;
inline constexpr uint64_t kMaxImagePixels = uint64_t(1) << 28;
inline constexpr int kMaxSampleCount = 1 << 20;

}  // namespace lanes
