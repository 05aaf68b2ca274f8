// `lanes render --crop` and `lanes merge`, through the binary: four uneven crops merged are
// the full render bit for bit (every channel, the header too), and each kind of bad merge is
// refused with exit 1, a message naming the files, and nothing written.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "io/image_io.h"
#include "small_cornell.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::RunLanesBinary;
using testing::TempDir;

std::string Quote(const std::string& s) { return "'" + s + "'"; }

bool SameFloats(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

constexpr const char* kAovs = " --aov albedo,normal,depth";
// Uneven crops that tile the 100x76 frame, none on the 32-pixel tile grid.
constexpr const char* kCrops[] = {"0,0,37,45", "37,0,100,45", "0,45,61,76", "61,45,100,76"};

class Merge : public ::testing::Test {
 protected:
  void SetUp() override { scene_ = testing::WriteSmallCornell(dir_.path()); }

  /// Renders the scene (extra: more options) to dir/name.exr; expects success.
  std::string RenderTo(const std::string& name, const std::string& extra, const std::string& scene = "") {
    const std::string exr = dir_.File(name + ".exr");
    const auto r = RunLanesBinary("render " + Quote(scene.empty() ? scene_ : scene) + " --quiet --seed 4" + extra +
                                  " -o " + Quote(exr));
    EXPECT_EQ(r.status, 0) << r.output;
    return exr;
  }
  std::string RenderCrop(int i, const std::string& extra = kAovs) {
    return RenderTo("part" + std::to_string(i), std::string(" --crop ") + kCrops[i] + extra);
  }
  testing::CommandResult MergeInto(const std::string& out, const std::vector<std::string>& parts) {
    std::string command = "merge " + Quote(dir_.File(out));
    for (const std::string& p : parts) command += " " + Quote(p);
    return RunLanesBinary(command);
  }
  /// The merge must fail with exit 1, print every phrase, and write neither OUT.exr nor OUT.png.
  void ExpectRefused(const std::vector<std::string>& parts, std::initializer_list<std::string> phrases) {
    const auto r = MergeInto("bad.exr", parts);
    EXPECT_EQ(r.status, 1) << r.output;
    for (const std::string& phrase : phrases) EXPECT_NE(r.output.find(phrase), std::string::npos) << phrase << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir_.File("bad.exr")));
    EXPECT_FALSE(std::filesystem::exists(dir_.File("bad.png")));
  }

  TempDir dir_;
  std::string scene_;
};

TEST_F(Merge, FourUnevenCropsGiveTheFullRenderBitForBit) {
  const std::string full = RenderTo("full", kAovs);
  std::vector<std::string> parts;
  for (int i = 0; i < 4; ++i) parts.push_back(RenderCrop(i));
  const ExrImage part0 = ReadExrImage(parts[0]);
  EXPECT_EQ(part0.header.data, (PixelWindow{0, 0, 37, 45}));
  EXPECT_EQ(part0.header.display, (PixelWindow{0, 0, testing::kSmallCornellWidth, testing::kSmallCornellHeight}));
  ASSERT_TRUE(part0.header.stamp);
  EXPECT_NE(part0.header.stamp->scene_hash, 0u);
  EXPECT_EQ(part0.header.stamp->spp, 2);
  EXPECT_EQ(part0.header.stamp->seed, 4u);
  EXPECT_FALSE(part0.header.stamp->partial);
  EXPECT_EQ(ReadPng(dir_.File("part0.png")).width, 37);  // the PNG holds just the crop

  const auto r = MergeInto("merged.exr", {parts[2], parts[0], parts[3], parts[1]});
  ASSERT_EQ(r.status, 0) << r.output;
  const ExrImage expected = ReadExrImage(full), merged = ReadExrImage(dir_.File("merged.exr"));
  EXPECT_EQ(merged.channels, expected.channels);
  EXPECT_EQ(merged.channels.size(), 10u);  // R, G, B, albedo.*, normal.*, depth.Z
  EXPECT_EQ(merged.header.data, expected.header.data);
  EXPECT_EQ(merged.header.display, expected.header.display);
  EXPECT_EQ(merged.header.stamp, expected.header.stamp);
  EXPECT_TRUE(SameFloats(merged.image.rgb, expected.image.rgb));
  ASSERT_EQ(merged.layers.size(), 3u);
  for (size_t i = 0; i < merged.layers.size(); ++i) {
    EXPECT_EQ(merged.layers[i].name, expected.layers[i].name);
    EXPECT_TRUE(SameFloats(merged.layers[i].values, expected.layers[i].values)) << merged.layers[i].name;
  }
  EXPECT_EQ(testing::ReadFile(dir_.File("merged.png")), testing::ReadFile(dir_.File("full.png")));
}

TEST_F(Merge, OneFullFramePartIsAFrame) {
  const std::string full = RenderTo("full", "");
  ASSERT_EQ(MergeInto("same.exr", {full}).status, 0);
  EXPECT_TRUE(SameFloats(ReadExrImage(dir_.File("same.exr")).image.rgb, ReadExrImage(full).image.rgb));
}

TEST_F(Merge, BadMergesAreRefused) {
  std::vector<std::string> parts;
  for (int i = 0; i < 4; ++i) parts.push_back(RenderCrop(i));
  const auto with_last = [&](const std::string& other) {
    return std::vector<std::string>{parts[0], parts[1], parts[2], other};
  };

  {
    SCOPED_TRACE("overlap");
    const std::string overlapping = RenderTo("overlap", std::string(" --crop 30,0,40,45") + kAovs);
    ExpectRefused({parts[0], parts[1], parts[2], parts[3], overlapping},
                  {parts[0] + " and " + overlapping + " overlap in pixels [30,37) x [0,45)"});
  }
  {
    SCOPED_TRACE("gap");
    ExpectRefused({parts[0], parts[1], parts[2]}, {"pixels [61,100) x [45,76) uncovered", "--crop 61,45,100,76"});
  }
  {
    SCOPED_TRACE("different scene");
    std::filesystem::create_directories(dir_.path() / "other");
    const std::string other_scene = testing::WriteSmallCornell(dir_.path() / "other");
    testing::WriteFile(other_scene, testing::ReadFile(other_scene) + " ");  // one byte more
    const std::string other = RenderTo("other", std::string(" --crop ") + kCrops[3] + kAovs, other_scene);
    ExpectRefused(with_last(other), {"different scenes", "lanes.sceneHash", parts[0], other});
  }
  {
    SCOPED_TRACE("spp");
    const std::string spp = RenderTo("spp", std::string(" --crop ") + kCrops[3] + kAovs + " --spp 3");
    ExpectRefused(with_last(spp), {"different settings", "spp (lanes.spp) is 2 in " + parts[0] + " but 3 in " + spp});
  }
  {
    SCOPED_TRACE("seed");
    const std::string seed = RenderTo("seed", std::string(" --crop ") + kCrops[3] + kAovs + " --seed 9");
    ExpectRefused(with_last(seed), {"the seed (lanes.seed) is 4 in " + parts[0] + " but 9 in " + seed});
  }
  {
    SCOPED_TRACE("channels");
    const std::string no_aovs = RenderTo("no_aovs", std::string(" --crop ") + kCrops[3]);
    ExpectRefused(with_last(no_aovs), {"different channels", parts[0] + " has 'albedo.B', " + no_aovs + " has not"});
  }

  // Files lanes render would not write as parts: written here through io/image_io.
  const ExrImage part3 = ReadExrImage(parts[3]);
  {
    SCOPED_TRACE("no lanes header");
    const std::string plain = dir_.File("plain.exr");
    WriteExr(plain, part3.image, part3.layers, ExrHeader{part3.header.display, part3.header.data, std::nullopt});
    ExpectRefused(with_last(plain), {plain + ": not a lanes render"});
  }
  {
    SCOPED_TRACE("partial");
    RenderStamp partial_stamp = *part3.header.stamp;
    partial_stamp.partial = true;
    const std::string partial = dir_.File("partial.exr");
    WriteExr(partial, part3.image, part3.layers, ExrHeader{part3.header.display, part3.header.data, partial_stamp});
    ExpectRefused(with_last(partial), {partial + ": is the partial image of an interrupted render"});
  }
  {
    SCOPED_TRACE("frame size");
    const std::string wider = dir_.File("wider.exr");
    WriteExr(wider, part3.image, part3.layers,
             ExrHeader{PixelWindow{0, 0, 120, 76}, part3.header.data, part3.header.stamp});
    ExpectRefused(with_last(wider), {"frames of different sizes", "100x76 [0,100) x [0,76) in " + parts[0],
                                     "120x76 [0,120) x [0,76) in " + wider});
  }
  {
    SCOPED_TRACE("not an EXR");
    testing::WriteFile(dir_.File("junk.exr"), "not an image");
    ExpectRefused(with_last(dir_.File("junk.exr")), {dir_.File("junk.exr") + ": cannot read EXR"});
  }

  // And the good set still merges after all that.
  EXPECT_EQ(MergeInto("good.exr", parts).status, 0);
}

TEST_F(Merge, UsageErrors) {
  EXPECT_EQ(RunLanesBinary("merge").status, 2);
  EXPECT_EQ(RunLanesBinary("merge " + Quote(dir_.File("out.exr"))).status, 2);
  EXPECT_EQ(RunLanesBinary("merge " + Quote(dir_.File("out.png")) + " a.exr").status, 2);
  EXPECT_EQ(RunLanesBinary("merge --frobnicate out.exr a.exr").status, 2);
}

TEST_F(Merge, CropOptionIsChecked) {
  for (const char* bad : {"1,2,3", "1,2,3,4,5", "a,0,1,1", "0,0,1,1,", "5,0,5,10", "0,9,10,3", "-1,0,10,10", "0 ,0,1,1"}) {
    const auto r = RunLanesBinary("render " + Quote(scene_) + " --quiet --crop '" + bad + "' -o " + Quote(dir_.File("x.exr")));
    EXPECT_EQ(r.status, 2) << bad << "\n" << r.output;
    EXPECT_NE(r.output.find("--crop"), std::string::npos) << r.output;
  }
  const auto outside = RunLanesBinary("render " + Quote(scene_) + " --quiet --crop 0,0,101,10 -o " + Quote(dir_.File("x.exr")));
  EXPECT_EQ(outside.status, 2);
  EXPECT_NE(outside.output.find("does not lie in the frame of 100x76 pixels"), std::string::npos) << outside.output;
  EXPECT_FALSE(std::filesystem::exists(dir_.File("x.exr")));
}

}  // namespace
}  // namespace lanes
