#pragma once
// The Mitsuba scene tests' shared loader: a scene body wrapped in Mitsuba 3's root element.

#include <string>

#include "render/assembly/scene_loader.h"
#include "test_util.h"

namespace lanes::testing {

/// Writes `body` inside <scene version="3.0.0"> to dir's m.xml and loads it (with `defines`).
inline Scene LoadMitsuba(const TempDir& dir, const std::string& body, const SceneDefines& defines = {}) {
  WriteFile(dir.File("m.xml"), "<scene version=\"3.0.0\">\n" + body + "\n</scene>\n");
  return LoadScene(dir.File("m.xml"), defines);
}

}  // namespace lanes::testing
