// Scene::input_hash and its recorder: the same bytes give the same hash wherever they lie and
// in whatever order they are read; one byte changed in any input file changes it.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <filesystem>
#include <tuple>

#include "core/input_recorder.h"
#include "io/image_io.h"
#include "render/assembly/scene_loader.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::ReadFile;
using testing::TempDir;
using testing::WriteFile;

// A scene that reads every kind of input: the XML, two meshes, a PNG texture, an EXR envmap.
constexpr const char* kSceneXml = R"(<scene>
  <integrator type="path_mis"/>
  <camera type="perspective"><integer name="width" value="8"/><integer name="height" value="6"/></camera>
  <mesh type="obj"><string name="filename" value="quad.obj"/>
    <bsdf type="diffuse"><texture type="bitmap" name="albedo"><string name="filename" value="tex.png"/></texture></bsdf>
  </mesh>
  <mesh type="obj"><string name="filename" value="meshes/tri.obj"/></mesh>
  <emitter type="envmap"><string name="filename" value="sky.exr"/></emitter>
</scene>
)";

void WriteScene(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "meshes");
  WriteFile((dir / "scene.xml").string(), kSceneXml);
  WriteFile((dir / "quad.obj").string(), testing::kQuadObj);
  WriteFile((dir / "meshes/tri.obj").string(), "v 0 0 1\nv 1 0 1\nv 0 1 1\nf 1 2 3\n");
  WritePng((dir / "tex.png").string(), RgbImage{2, 2, std::vector<float>(12, 0.25f)});
  WriteExr((dir / "sky.exr").string(), RgbImage{4, 2, std::vector<float>(24, 1.0f)});
}

uint64_t HashOf(const std::filesystem::path& dir) {
  testing::QuietWarnings quiet;
  return LoadScene((dir / "scene.xml").string()).input_hash;
}

/// Replaces the first `from` in the file by `to`, of the same length: one byte changed.
void ChangeOneByte(const std::filesystem::path& file, const std::string& from, const std::string& to) {
  std::string bytes = ReadFile(file.string());
  const size_t at = bytes.find(from);
  ASSERT_NE(at, std::string::npos) << file;
  ASSERT_EQ(from.size(), to.size());
  bytes.replace(at, from.size(), to);
  WriteFile(file.string(), bytes);
}

TEST(InputHash, SameFilesSameHash) {
  TempDir dir;
  WriteScene(dir.path());
  const uint64_t h = HashOf(dir.path());
  EXPECT_NE(h, 0u);
  EXPECT_EQ(HashOf(dir.path()), h);
}

TEST(InputHash, CopyElsewhereSameHash) {
  TempDir dir;
  WriteScene(dir.path() / "here");
  std::filesystem::create_directories(dir.path() / "elsewhere");
  std::filesystem::copy(dir.path() / "here", dir.path() / "elsewhere/deeper", std::filesystem::copy_options::recursive);
  EXPECT_EQ(HashOf(dir.path() / "elsewhere/deeper"), HashOf(dir.path() / "here"));
}

TEST(InputHash, OneByteInAnyInputChangesIt) {
  TempDir dir;
  WriteScene(dir.path());
  const uint64_t original = HashOf(dir.path());
  // Edits that leave the files valid (a flipped byte in compressed image data would not).
  const std::tuple<const char*, const char*, const char*> edits[] = {
      {"scene.xml", "value=\"8\"", "value=\"9\""}, {"quad.obj", "v 1 1 0", "v 1 1 1"}, {"meshes/tri.obj", "v 0 0 1", "v 0 0 2"}};
  for (const auto& [name, from, to] : edits) {
    SCOPED_TRACE(name);
    const std::string path = (dir.path() / name).string();
    const std::string saved = ReadFile(path);
    ChangeOneByte(path, from, to);
    EXPECT_NE(HashOf(dir.path()), original);
    WriteFile(path, saved);
  }
  // Images: one pixel different.
  std::vector<float> texels(12, 0.25f);
  texels[4] = 0.5f;
  WritePng(dir.File("tex.png"), RgbImage{2, 2, texels});
  EXPECT_NE(HashOf(dir.path()), original);
  WritePng(dir.File("tex.png"), RgbImage{2, 2, std::vector<float>(12, 0.25f)});
  EXPECT_EQ(HashOf(dir.path()), original);
  std::vector<float> sky(24, 1.0f);
  sky[7] = 2.0f;
  WriteExr(dir.File("sky.exr"), RgbImage{4, 2, sky});
  EXPECT_NE(HashOf(dir.path()), original);
  WriteExr(dir.File("sky.exr"), RgbImage{4, 2, std::vector<float>(24, 1.0f)});
  EXPECT_EQ(HashOf(dir.path()), original);
}

TEST(InputHash, RecordersNest) {
  TempDir dir;
  WriteScene(dir.path());
  testing::QuietWarnings quiet;
  InputRecorder outer;
  const Scene scene = LoadScene(dir.File("scene.xml"));
  // The nested recorder in LoadScene saw the same five files as the outer one.
  EXPECT_EQ(outer.file_count(), 5u);
  EXPECT_EQ(outer.Hash(), scene.input_hash);
}

TEST(InputRecorder, OrderAndThreadsDoNotMatter) {
  uint64_t serial = 0;
  {
    InputRecorder r;
    for (int i = 0; i < 64; ++i) InputRecorder::RecordBytes("file " + std::to_string(i));
    serial = r.Hash();
    EXPECT_EQ(r.file_count(), 64u);
  }
  InputRecorder reversed;
  for (int i = 63; i >= 0; --i) InputRecorder::RecordBytes("file " + std::to_string(i));
  EXPECT_EQ(reversed.Hash(), serial);
  InputRecorder parallel;
  tbb::parallel_for(0, 64, [](int i) { InputRecorder::RecordBytes("file " + std::to_string(i)); });
  EXPECT_EQ(parallel.Hash(), serial);
  InputRecorder other;
  for (int i = 0; i < 64; ++i) InputRecorder::RecordBytes("file " + std::to_string(i == 5 ? 99 : i));
  EXPECT_NE(other.Hash(), serial);
}

TEST(InputRecorder, NothingHappensWithoutARecorder) {
  EXPECT_NO_THROW(InputRecorder::RecordFile("/no/such/file/anywhere"));
  InputRecorder r;
  EXPECT_THROW(InputRecorder::RecordFile("/no/such/file/anywhere"), Error);
}

}  // namespace
}  // namespace lanes
