// The lanes command end to end: images written (and read back through OpenEXR), statistics,
// determinism across thread counts, and exit codes and messages for bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/image_io.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::RunLanesBinary;
using testing::TempDir;
using testing::WriteFile;

/// A small ao scene of a quad seen from the front, plus a second quad casting occlusion.
void WriteSmallScene(const TempDir& dir, const std::string& integrator = R"(<integrator type="ao"/>)",
                     int spp = 4) {
  WriteFile(dir.File("quad.obj"), testing::kQuadObj);
  WriteFile(dir.File("scene.xml"), R"(<scene>
  )" + integrator + R"(
  <sampler type="independent"><integer name="sampleCount" value=")" + std::to_string(spp) + R"("/></sampler>
  <camera type="perspective">
    <transform name="toWorld"><lookat origin="0.3, 0.2, 8" target="0, 0, 0" up="0, 1, 0"/></transform>
    <integer name="width" value="48"/><integer name="height" value="40"/>
  </camera>
  <mesh type="obj"><string name="filename" value="quad.obj"/></mesh>
  <mesh type="obj"><string name="filename" value="quad.obj"/>
    <transform name="toWorld"><scale value="0.3 0.3 0.3"/><rotate axis="0 1 0" angle="60"/><translate value="0.2 0 0.4"/></transform>
  </mesh>
</scene>
)");
}

using testing::ReadFile;

TEST(Cli, RenderWritesExrAndPngNextToTheScene) {
  TempDir dir;
  WriteSmallScene(dir);
  auto r = RunLanesBinary("render '" + dir.File("scene.xml") + "' --stats-json '" + dir.File("stats.json") + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_TRUE(std::filesystem::exists(dir.File("scene.exr")));
  ASSERT_TRUE(std::filesystem::exists(dir.File("scene.png")));
  RgbImage img = ReadExr(dir.File("scene.exr"));
  EXPECT_EQ(img.width, 48);
  EXPECT_EQ(img.height, 40);
  // ao values are averages of 0/1 visibility: all in [0, 1], some hit the quad (> 0), and
  // the corners see the background (0).
  double sum = 0;
  for (float v : img.rgb) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f + 1e-5f);
    sum += v;
  }
  EXPECT_GT(sum, 0.0);
  EXPECT_EQ(img.rgb[0], 0.0f);
  // No temporary files are left behind.
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  const std::string json = ReadFile(dir.File("stats.json"));
  for (const char* key : {"\"load_ms\"", "\"build_ms\"", "\"render_ms\"", "\"triangles\": 4", "\"rays\"", "\"spp\": 4"})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  EXPECT_NE(r.output.find("Mrays/s"), std::string::npos) << r.output;
}

TEST(Cli, SameImageForOneAndTwoThreads) {
  TempDir dir;
  WriteSmallScene(dir, R"(<integrator type="av"><float name="length" value="1.5"/></integrator>)", 8);
  ASSERT_EQ(RunLanesBinary("render '" + dir.File("scene.xml") + "' --quiet --threads 1 -o '" + dir.File("one.exr") + "'").status, 0);
  ASSERT_EQ(RunLanesBinary("render '" + dir.File("scene.xml") + "' --quiet --threads 2 -o '" + dir.File("two.exr") + "'").status, 0);
  RgbImage a = ReadExr(dir.File("one.exr")), b = ReadExr(dir.File("two.exr"));
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  EXPECT_TRUE(a.rgb == b.rgb) << "pixels differ between 1 and 2 threads";
  // A different seed gives a different image (the seed is really used).
  ASSERT_EQ(RunLanesBinary("render '" + dir.File("scene.xml") + "' --quiet --seed 7 -o '" + dir.File("seed.exr") + "'").status, 0);
  EXPECT_FALSE(ReadExr(dir.File("seed.exr")).rgb == a.rgb);
}

TEST(Cli, NoriShorthandAndOutputOption) {
  TempDir dir;
  WriteSmallScene(dir, R"(<integrator type="normals"/>)", 1);
  auto r = RunLanesBinary("'" + dir.File("scene.xml") + "' --no-gui --quiet --spp 2 -o '" + dir.File("out.png") + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir.File("out.exr")));
  EXPECT_TRUE(std::filesystem::exists(dir.File("out.png")));
  EXPECT_FALSE(std::filesystem::exists(dir.File("scene.exr")));
  EXPECT_EQ(r.output, "");  // --quiet
}

TEST(Cli, BvhCommandPrintsJson) {
  TempDir dir;
  WriteFile(dir.File("quad.obj"), testing::kQuadObj);
  auto r = RunLanesBinary("bvh '" + dir.File("quad.obj") + "' --json --threads 1");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* key : {"\"triangles\": 2", "\"build_ms\"", "\"interior_nodes\"", "\"leaf_nodes\"",
                          "\"avg_tris_per_leaf\"", "\"bvh_bytes\"", "\"sah_cost\""})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << " in " << r.output;
  EXPECT_EQ(r.output.front(), '{');
}

/// Runs a render that must fail: exit status 1, the message, and no image or temp file.
void ExpectRenderFails(const TempDir& dir, const std::string& scene_text, const std::string& expect) {
  WriteFile(dir.File("bad.xml"), scene_text);
  auto r = RunLanesBinary("render '" + dir.File("bad.xml") + "'");
  EXPECT_EQ(r.status, 1) << scene_text << "\n" << r.output;
  EXPECT_NE(r.output.find("lanes: error: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(expect), std::string::npos) << "expected '" << expect << "' in: " << r.output;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name.find(".exr") == std::string::npos && name.find(".png") == std::string::npos) << name;
  }
}

TEST(Cli, BadInputExitsNonZeroWithMessageAndNoImage) {
  TempDir dir;
  WriteFile(dir.File("quad.obj"), testing::kQuadObj);
  WriteFile(dir.File("nan.obj"), "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  WriteFile(dir.File("range.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  std::string garbage;
  for (int i = 0; i < 2000; ++i) garbage += char((i * 131) % 256);
  WriteFile(dir.File("garbage.obj"), garbage);
  const std::string ok_head = R"(<scene><integrator type="normals"/><camera type="perspective"><integer name="width" value="4"/><integer name="height" value="4"/></camera>)";
  ExpectRenderFails(dir, "<scene><integrator type=\"normals\"/>", "bad.xml:1:");
  ExpectRenderFails(dir, "", "bad.xml");
  ExpectRenderFails(dir, "<scene><integrator type=\"normals\"/></scene>", "no <camera>");
  ExpectRenderFails(dir, ok_head + "<sphere/></scene>", "bad.xml:1:");
  ExpectRenderFails(dir, ok_head + "<mesh type=\"obj\"><string name=\"filename\" value=\"missing.obj\"/></mesh></scene>", "missing.obj");
  ExpectRenderFails(dir, ok_head + "<mesh type=\"obj\"><string name=\"filename\" value=\"nan.obj\"/></mesh></scene>", "nan.obj:1:");
  ExpectRenderFails(dir, ok_head + "<mesh type=\"obj\"><string name=\"filename\" value=\"range.obj\"/></mesh></scene>", "range.obj");
  ExpectRenderFails(dir, ok_head + "<mesh type=\"obj\"><string name=\"filename\" value=\"garbage.obj\"/></mesh></scene>", "garbage.obj");
  ExpectRenderFails(dir, ok_head + "<mesh type=\"obj\"><float name=\"filename\" value=\"1\"/></mesh></scene>", "bad.xml:1:");
  ExpectRenderFails(dir, R"(<scene><integrator type="normals"/><camera type="perspective"><integer name="width" value="-3"/></camera></scene>)", "'width'");
  ExpectRenderFails(dir, ok_head + R"(<sampler type="independent"><integer name="sampleCount" value="0"/></sampler></scene>)", "sampleCount");
  auto missing = RunLanesBinary("render '" + dir.File("does-not-exist.xml") + "'");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.output.find("does-not-exist.xml"), std::string::npos) << missing.output;
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(RunLanesBinary("").status, 2);
  EXPECT_EQ(RunLanesBinary("frobnicate").status, 2);
  EXPECT_EQ(RunLanesBinary("render").status, 2);
  EXPECT_EQ(RunLanesBinary("render x.xml --spp 0").status, 2);
  EXPECT_EQ(RunLanesBinary("render x.xml --spp abc").status, 2);
  EXPECT_EQ(RunLanesBinary("render x.xml --threads -1").status, 2);
  EXPECT_EQ(RunLanesBinary("render x.xml --bogus").status, 2);
  EXPECT_EQ(RunLanesBinary("--help").status, 0);
}

}  // namespace
}  // namespace lanes
