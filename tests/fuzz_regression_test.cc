// Replays every checked-in fuzz input through the fuzz targets' own entry points, in the
// normal build: the seed corpus (fuzz/corpus/<target>/) and the reproducers of every bug the
// fuzzers found (fuzz/regressions/<target>/, named after what they broke). A reproducer that
// crashes or trips a check fails here without clang or libFuzzer.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_targets.h"

namespace lanes {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> InputsOf(const std::string& target, const char* kind) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(LANES_SOURCE_DIR) / "fuzz" / kind / target;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().filename() != "README") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<uint8_t> ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <typename Target>
size_t Replay(const std::string& target, Target&& run) {
  size_t count = 0;
  for (const char* kind : {"corpus", "regressions"}) {
    for (const fs::path& file : InputsOf(target, kind)) {
      SCOPED_TRACE(file.string());
      const std::vector<uint8_t> bytes = ReadBytes(file);
      run(std::span<const uint8_t>(bytes));
      ++count;
    }
  }
  return count;
}

TEST(FuzzRegression, SceneXml) { EXPECT_GE(Replay("scene_xml", fuzz::FuzzSceneXml), 4u); }
TEST(FuzzRegression, Obj) { EXPECT_GE(Replay("obj", fuzz::FuzzObj), 4u); }
TEST(FuzzRegression, Ply) { EXPECT_GE(Replay("ply", fuzz::FuzzPly), 4u); }
TEST(FuzzRegression, Serialized) { EXPECT_GE(Replay("serialized", fuzz::FuzzSerialized), 4u); }
TEST(FuzzRegression, RayFiles) { EXPECT_GE(Replay("ray_files", fuzz::FuzzRayFiles), 4u); }

}  // namespace
}  // namespace lanes
