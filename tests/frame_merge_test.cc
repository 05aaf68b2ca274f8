// io/frame_merge on its own, with small synthetic parts: where each part's pixels and layers
// land, and which rectangle a gap or an overlap is reported as.
#include <gtest/gtest.h>

#include "io/frame_merge.h"
#include "test_util.h"

namespace lanes {
namespace {

constexpr PixelWindow kFrame{0, 0, 5, 4};

/// A part whose pixel (x, y) holds rgb (x, y, tag) and a one-channel layer "depth.Z" = 10 * tag.
FramePart MakePart(const std::string& name, const PixelWindow& window, float tag) {
  FramePart p{name, {}};
  p.exr.header = {kFrame, window, RenderStamp{0xabc, 4, 7, false}};
  p.exr.image = {window.width(), window.height(), {}};
  ImageLayer depth{"depth", {"Z"}, {}};
  for (int y = window.y0; y < window.y1; ++y)
    for (int x = window.x0; x < window.x1; ++x) {
      p.exr.image.rgb.insert(p.exr.image.rgb.end(), {float(x), float(y), tag});
      depth.values.push_back(10 * tag);
    }
  p.exr.layers.push_back(depth);
  p.exr.channels = {"B", "G", "R", "depth.Z"};
  return p;
}

TEST(FrameMerge, PartsLandInTheirPlaces) {
  const std::vector<FramePart> parts = {MakePart("a", {0, 0, 2, 4}, 1), MakePart("b", {2, 0, 5, 1}, 2),
                                        MakePart("c", {2, 1, 5, 4}, 3)};
  const ExrImage frame = MergeFrameParts(parts);
  EXPECT_EQ(frame.header.data, kFrame);
  EXPECT_EQ(frame.header.display, kFrame);
  EXPECT_EQ(frame.header.stamp, parts[0].exr.header.stamp);
  ASSERT_EQ(frame.image.rgb.size(), 3u * 20);
  ASSERT_EQ(frame.layers.size(), 1u);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) {
      const float tag = x < 2 ? 1.0f : (y < 1 ? 2.0f : 3.0f);
      const size_t i = size_t(y) * 5 + x;
      EXPECT_EQ(frame.image.rgb[3 * i], float(x));
      EXPECT_EQ(frame.image.rgb[3 * i + 1], float(y));
      EXPECT_EQ(frame.image.rgb[3 * i + 2], tag) << x << "," << y;
      EXPECT_EQ(frame.layers[0].values[i], 10 * tag);
    }
}

TEST(FrameMerge, GapsAndOverlapsAreNamed) {
  using testing::ErrorMessage;
  // An L-shaped gap: the first row's missing run is reported whole.
  const std::vector<FramePart> gap = {MakePart("a", {0, 0, 2, 4}, 1), MakePart("c", {2, 2, 5, 4}, 3)};
  EXPECT_NE(ErrorMessage([&] { CheckFrameParts(gap); }).find("pixels [2,5) x [0,2) uncovered"), std::string::npos)
      << ErrorMessage([&] { CheckFrameParts(gap); });
  const std::vector<FramePart> overlap = {MakePart("a", {0, 0, 3, 4}, 1), MakePart("c", {2, 0, 5, 4}, 3)};
  EXPECT_EQ(ErrorMessage([&] { CheckFrameParts(overlap); }), "a and c overlap in pixels [2,3) x [0,4)");
  const std::vector<FramePart> twice = {MakePart("a", kFrame, 1), MakePart("a", kFrame, 1)};
  EXPECT_EQ(ErrorMessage([&] { CheckFrameParts(twice); }), "a is given twice");
  std::vector<FramePart> outside = {MakePart("a", kFrame, 1)};
  outside[0].exr.header.data = {0, 0, 5, 5};
  EXPECT_NE(ErrorMessage([&] { CheckFrameParts(outside); }).find("do not lie in the frame [0,5) x [0,4)"),
            std::string::npos);
  EXPECT_EQ(ErrorMessage([&] { CheckFrameParts({}); }), "no parts to merge");
  EXPECT_EQ(ErrorMessage([&] { CheckFrameParts(std::vector<FramePart>{MakePart("a", kFrame, 1)}); }), "");
}

TEST(FrameMerge, ManySmallPartsAndOneMissing) {
  // A farm's worth of parts: every pixel of the frame its own part, but (3, 2).
  std::vector<FramePart> parts;
  for (int y = 0; y < kFrame.y1; ++y)
    for (int x = 0; x < kFrame.x1; ++x)
      if (x != 3 || y != 2) parts.push_back(MakePart(std::to_string(x) + "_" + std::to_string(y), {x, y, x + 1, y + 1}, 1));
  EXPECT_NE(testing::ErrorMessage([&] { CheckFrameParts(parts); }).find("pixels [3,4) x [2,3) uncovered"),
            std::string::npos);
  parts.push_back(MakePart("3_2", {3, 2, 4, 3}, 1));
  EXPECT_EQ(MergeFrameParts(parts).image.rgb[3 * (2 * 5 + 3)], 3.0f);
}

}  // namespace
}  // namespace lanes
