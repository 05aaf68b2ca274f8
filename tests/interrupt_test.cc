// Ctrl-C (or SIGTERM) during `lanes render`, end to end on the real binary: the first signal
// stops the render and writes the partial image as name.partial.exr/.png (whole files, never
// the final names), exit status 130; a second SIGINT quits at once.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "io/image_io.h"
#include "running_process.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::Running;
using testing::TempDir;
using testing::WriteFile;

/// An ao render that takes many seconds (hundreds of tiles at 256 spp), so that it is still
/// running when the test interrupts it after its first tile.
void WriteSlowScene(const TempDir& dir) {
  WriteFile(dir.File("quad.obj"), testing::kQuadObj);
  WriteFile(dir.File("slow.xml"), R"(<scene>
  <integrator type="ao"/>
  <sampler type="independent"><integer name="sampleCount" value="256"/></sampler>
  <camera type="perspective">
    <transform name="toWorld"><lookat origin="0.3, 0.2, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
    <integer name="width" value="640"/><integer name="height" value="480"/>
  </camera>
  <mesh type="obj"><string name="filename" value="quad.obj"/></mesh>
</scene>
)");
}

bool IsCompletePng(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return bytes.size() > 20 && bytes.compare(1, 3, "PNG") == 0 &&
         bytes.compare(bytes.size() - 8, 4, "IEND") == 0;
}

std::vector<std::string> Leftovers(const TempDir& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    const std::string name = e.path().filename().string();
    if (name != "quad.obj" && name != "slow.xml") names.push_back(name);
  }
  return names;
}

/// The first `signal` during a render stops it and writes the partial image under its own name.
void ExpectFirstSignalWritesThePartialImage(int signal) {
  TempDir dir;
  WriteSlowScene(dir);
  Running lanes({"render", dir.File("slow.xml"), "--threads", "2"});
  ASSERT_TRUE(lanes.started());
  // The progress line comes after the first tile, once the handler is in place.
  ASSERT_TRUE(lanes.WaitFor("rendering: ", 120)) << lanes.output();
  lanes.Signal(signal);
  EXPECT_EQ(lanes.Wait(), 130) << lanes.output();
  EXPECT_NE(lanes.output().find("partial image written to " + dir.File("slow.partial.exr")), std::string::npos)
      << lanes.output();

  // The final names are untouched; the partial pair is whole; nothing else is left.
  EXPECT_FALSE(std::filesystem::exists(dir.File("slow.exr")));
  EXPECT_FALSE(std::filesystem::exists(dir.File("slow.png")));
  std::vector<std::string> left = Leftovers(dir);
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"slow.partial.exr", "slow.partial.png"}));
  EXPECT_TRUE(IsCompletePng(dir.File("slow.partial.png")));
  const RgbImage partial = ReadExr(dir.File("slow.partial.exr"));
  ASSERT_EQ(partial.width, 640);
  ASSERT_EQ(partial.height, 480);
  // Rendered tiles see the quad (ao > 0); the render stopped long before the last tiles.
  size_t lit = 0;
  for (float v : partial.rgb) lit += v > 0;
  EXPECT_GT(lit, 0u);
  EXPECT_LT(lit, partial.rgb.size() / 2) << "the render should have been stopped early";
}

TEST(Interrupt, FirstCtrlCWritesThePartialImageUnderItsOwnName) { ExpectFirstSignalWritesThePartialImage(SIGINT); }

TEST(Interrupt, SigtermStopsLikeCtrlC) {
  // What mpirun sends every rank on a Ctrl-C, and what a batch system sends at the end of a job.
  ExpectFirstSignalWritesThePartialImage(SIGTERM);
}

TEST(Interrupt, SecondCtrlCQuitsAtOnceWithoutAFinalImage) {
  TempDir dir;
  WriteSlowScene(dir);
  Running lanes({"render", dir.File("slow.xml"), "-o", dir.File("out.exr")});
  ASSERT_TRUE(lanes.started());
  ASSERT_TRUE(lanes.WaitFor("rendering: ", 120)) << lanes.output();
  const auto start = std::chrono::steady_clock::now();
  lanes.Signal(SIGINT);
  ASSERT_TRUE(lanes.WaitFor("Ctrl-C again", 30)) << lanes.output();
  lanes.Signal(SIGINT);
  EXPECT_EQ(lanes.Wait(), 130) << lanes.output();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 30.0);
  EXPECT_FALSE(std::filesystem::exists(dir.File("out.exr")));
  EXPECT_FALSE(std::filesystem::exists(dir.File("out.png")));
  // If the second signal came while the partial pair was being written, at most that pair (or
  // its temporaries) may be there; never a final-name image.
  for (const std::string& name : Leftovers(dir)) EXPECT_NE(name.find(".partial."), std::string::npos) << name;
}

}  // namespace
}  // namespace lanes
