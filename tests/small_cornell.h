#pragma once
// The bundled Cornell box (scenes/cornell) made small for tests: copied into a directory at a
// frame size that is no multiple of the 32-pixel tiles, a few samples, and a Gaussian filter of
// radius 2, so that a pixel near a crop's edge takes samples from tiles outside the crop.

#include <filesystem>
#include <string>

#include "test_util.h"

namespace lanes::testing {

inline constexpr int kSmallCornellWidth = 100, kSmallCornellHeight = 76;

/// Writes dir/`file` (the bundled Cornell box with `integrator`, a whole XML element, instead of
/// its path tracer, at width x height) and its meshes; returns the scene's path. `spp` > 0
/// replaces the sampler's 64 samples; `gaussian2` adds a Gaussian filter of radius 2.
inline std::string WriteCornell(const std::filesystem::path& dir, const std::string& file,
                                const std::string& integrator, int width, int height, int spp = 0,
                                bool gaussian2 = false) {
  const std::filesystem::path source = std::filesystem::path(LANES_SOURCE_DIR) / "scenes/cornell";
  for (const auto& entry : std::filesystem::directory_iterator(source))
    if (entry.path().extension() == ".obj")
      std::filesystem::copy_file(entry.path(), dir / entry.path().filename(),
                                 std::filesystem::copy_options::overwrite_existing);
  std::string xml = ReadFile((source / "cornell.xml").string());
  const auto replace = [&xml](const std::string& from, const std::string& to) {
    const size_t at = xml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) xml.replace(at, from.size(), to);
  };
  replace(R"(<integrator type="path_mis"/>)", integrator);
  if (spp > 0)
    replace(R"(<integer name="sampleCount" value="64"/>)", "<integer name=\"sampleCount\" value=\"" + std::to_string(spp) + "\"/>");
  replace(R"(<integer name="width" value="512"/>)", "<integer name=\"width\" value=\"" + std::to_string(width) + "\"/>");
  replace(R"(<integer name="height" value="512"/>)",
          "<integer name=\"height\" value=\"" + std::to_string(height) + "\"/>" +
              (gaussian2 ? "\n\t\t<rfilter type=\"gaussian\"><float name=\"radius\" value=\"2\"/></rfilter>" : ""));
  const std::string path = (dir / file).string();
  WriteFile(path, xml);
  return path;
}

/// The small variant: dir/cornell.xml at kSmallCornellWidth x kSmallCornellHeight with a
/// radius-2 Gaussian, `integrator` a type name (e.g. "path_mis" or "ao").
inline std::string WriteSmallCornell(const std::filesystem::path& dir, const std::string& integrator = "path_mis",
                                     int spp = 2) {
  return WriteCornell(dir, "cornell.xml", "<integrator type=\"" + integrator + "\"/>", kSmallCornellWidth,
                      kSmallCornellHeight, spp, /*gaussian2=*/true);
}

}  // namespace lanes::testing
