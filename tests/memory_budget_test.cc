// Refusing what cannot fit: the budget and its override, and each place that checks it
// (image, OBJ load, BVH build) refusing before it allocates.

#include "core/memory_budget.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <functional>
#include <string>

#include "accel/accel.h"
#include "geometry/obj_loader.h"
#include "render/camera/film.h"
#include "render/assembly/scene_loader.h"
#include "scene/scene_node.h"
#include "scene/xml_reader.h"
#include "test_util.h"

namespace lanes {
namespace {

/// Sets LANES_MEMORY_LIMIT for one scope.
class ScopedLimit {
 public:
  explicit ScopedLimit(const char* value) { ::setenv(kMemoryLimitVariable, value, 1); }
  ~ScopedLimit() { ::unsetenv(kMemoryLimitVariable); }
};

using testing::ErrorMessage;

TEST(MemoryBudget, DefaultsToWhatTheMachineHas) {
  ::unsetenv(kMemoryLimitVariable);
  const uint64_t physical = uint64_t(::sysconf(_SC_PHYS_PAGES)) * uint64_t(::sysconf(_SC_PAGESIZE));
  EXPECT_GT(MemoryBudgetBytes(), uint64_t(64) << 20);
  EXPECT_LE(MemoryBudgetBytes(), physical);
}

TEST(MemoryBudget, EnvironmentLowersIt) {
  {
    ScopedLimit limit("1M");
    EXPECT_EQ(MemoryBudgetBytes(), uint64_t(1) << 20);
  }
  const uint64_t system = MemoryBudgetBytes();
  {
    ScopedLimit limit("2GB");  // never raises it
    EXPECT_EQ(MemoryBudgetBytes(), std::min(uint64_t(2) << 30, system));
    ScopedLimit huge("1T");
    EXPECT_EQ(MemoryBudgetBytes(), std::min(uint64_t(1) << 40, system));
  }
  {
    ScopedLimit limit("12345");
    EXPECT_EQ(MemoryBudgetBytes(), 12345u);
  }
  for (const char* bad : {"lots", "-1", "1Q", "99999999999999999999999", "2G2"}) {
    ScopedLimit limit(bad);
    EXPECT_NE(ErrorMessage([] { MemoryBudgetBytes(); }).find(kMemoryLimitVariable), std::string::npos) << bad;
  }
}

TEST(MemoryBudget, CheckNamesSizesAndPlace) {
  ScopedLimit limit("1M");
  CheckFitsInMemory(uint64_t(1) << 20, "exactly the budget", SourceLocation{"a.xml", 3, 4});
  const std::string message =
      ErrorMessage([] { CheckFitsInMemory(uint64_t(3) << 30, "the thing", SourceLocation{"a.xml", 3, 4}); });
  EXPECT_NE(message.find("a.xml:3:4: the thing needs about 3.0 GiB"), std::string::npos) << message;
  EXPECT_NE(message.find("1.0 MiB"), std::string::npos) << message;
  EXPECT_EQ(FormatBytes(512), "512 bytes");
  EXPECT_EQ(SaturatingMul(uint64_t(1) << 40, uint64_t(1) << 40), UINT64_MAX);
  EXPECT_EQ(SaturatingAdd(UINT64_MAX, 1), UINT64_MAX);
}

TEST(MemoryBudget, ImageEstimateCoversTheRender) {
  // Film sums (16 B), a worst-case set of pending blocks (> 16 B), resolved RGB (12 B), PNG (3 B).
  EXPECT_GE(RenderImageBytes(1000, 1000), uint64_t(47) * 1000 * 1000);
  EXPECT_LT(RenderImageBytes(1000, 1000), uint64_t(80) * 1000 * 1000);
  EXPECT_EQ(RenderImageBytes(0, 7), 0u);
  // The largest image the loader's pixel limit allows is about 16 GiB: refused on a machine
  // with less, allowed on one with more.
  EXPECT_GT(RenderImageBytes(32768, 8192), uint64_t(12) << 30);
}

TEST(MemoryBudget, CameraRefusesAnImageThatCannotFit) {
  const std::string scene = R"(<scene>
  <integrator type="ao"/>
  <camera type="perspective"><integer name="width" value="4096"/><integer name="height" value="4096"/></camera>
</scene>)";
  const auto root = ParseSceneText(scene, "big.xml");
  {
    ScopedLimit limit("256M");
    const std::string message = ErrorMessage([&] { AssembleScene(*root, "big.xml"); });
    EXPECT_NE(message.find("big.xml:3:"), std::string::npos) << message;
    EXPECT_NE(message.find("4096x4096"), std::string::npos) << message;
  }
  EXPECT_NO_THROW(AssembleScene(*root, "big.xml"));  // 1 GiB fits this machine
}

TEST(MemoryBudget, ObjLoadIsRefusedBeforeParsing) {
  std::string text;
  for (int i = 0; i < 3000; ++i) text += "v " + std::to_string(i) + " 1 " + std::to_string(i % 5) + "\n";
  for (int i = 1; i + 2 <= 3000; ++i) text += "f " + std::to_string(i) + " " + std::to_string(i + 1) + " " + std::to_string(i + 2) + "\n";
  const MeshSoA loaded = LoadObjText(text, "m.obj");
  EXPECT_EQ(loaded.TriangleCount() + loaded.dropped_degenerate, 2998u);
  ScopedLimit limit("64K");
  const std::string message = ErrorMessage([&] { LoadObjText(text, "m.obj"); });
  EXPECT_NE(message.find("m.obj: loading this mesh (3000 vertices, 2998 faces) needs about"), std::string::npos)
      << message;
}

TEST(MemoryBudget, BvhBuildIsRefusedBeforeBuilding) {
  MeshSoA m;
  for (int i = 0; i < 3000; ++i) {
    m.px.push_back(float(i)), m.py.push_back(float(i % 7)), m.pz.push_back(0.0f);
  }
  for (uint32_t i = 0; i + 2 < 3000; ++i) m.i0.push_back(i), m.i1.push_back(i + 1), m.i2.push_back(i + 2);
  const MeshSoA* list[] = {&m};
  ScopedLimit limit("64K");
  EXPECT_NE(ErrorMessage([&] { Accel::Build(list); }).find("building the BVH over 2998 triangles"), std::string::npos);
}

}  // namespace
}  // namespace lanes
