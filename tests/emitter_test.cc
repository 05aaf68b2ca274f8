// LoadEmitter: each type's properties and defaults, and errors that name file:line:column.
#include "render/lights/emitter.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <memory>
#include <string>

#include "core/error.h"
#include "core/log.h"
#include "io/image_io.h"
#include "scene/scene_node.h"
#include "scene/xml_reader.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::TempDir;

/// The scene file's first child, which the text must make an <emitter>; the emitter starts on
/// line 2 of `path`.
struct Parsed {
  std::unique_ptr<SceneNode> root;
  const SceneNode& emitter() const { return *root->children.front(); }
};
Parsed Parse(const std::string& emitter_xml, const std::string& path = "dir/scene.xml") {
  Parsed p{ParseSceneText("<scene>\n" + emitter_xml + "\n</scene>\n", path)};
  EXPECT_EQ(p.root->children.size(), 1u);
  return p;
}

/// The message LoadEmitter throws for the emitter, or "" if it loads.
std::string LoadError(const std::string& emitter_xml, const std::string& path = "dir/scene.xml") {
  const Parsed p = Parse(emitter_xml, path);
  return testing::ErrorMessage([&] { LoadEmitter(p.emitter()); });
}

TEST(LoadEmitter, EachTypeReadsEveryProperty) {
  {
    const Parsed p = Parse(R"(<emitter type="area"><color name="radiance" value="1 2 3"/></emitter>)");
    const EmitterDesc d = LoadEmitter(p.emitter());
    EXPECT_EQ(d.type, EmitterType::kArea);
    EXPECT_EQ(d.radiance, Vec3(1, 2, 3));
    EXPECT_EQ(d.location.line, 2);
    EXPECT_TRUE(p.emitter().properties.UnreadNames().empty());
  }
  {
    const Parsed p = Parse(R"(<emitter type="point"><point name="position" value="1 2 3"/>
      <color name="power" value="4 5 6"/></emitter>)");
    const EmitterDesc d = LoadEmitter(p.emitter());
    EXPECT_EQ(d.type, EmitterType::kPoint);
    EXPECT_EQ(d.position, Vec3(1, 2, 3));
    EXPECT_EQ(d.power, Vec3(4, 5, 6));
    EXPECT_TRUE(p.emitter().properties.UnreadNames().empty());
  }
  {
    const Parsed p = Parse(R"(<emitter type="distantdisk"><color name="radiance" value="1 1 1"/>
      <float name="thetaA" value="12.5"/>
      <transform name="toWorld"><rotate axis="1 0 0" angle="-90"/><translate value="3 4 5"/></transform></emitter>)");
    const EmitterDesc d = LoadEmitter(p.emitter());
    EXPECT_EQ(d.type, EmitterType::kDistantDisk);
    EXPECT_FLOAT_EQ(d.theta_a, 12.5f);
    // The rotation turns +z into +y; the translation is accepted (and means nothing at infinity).
    const Vec3 axis = d.to_world.ApplyVector(Vec3(0, 0, 1));
    EXPECT_NEAR(axis.y, 1.0f, 1e-6f);
    EXPECT_TRUE(p.emitter().properties.UnreadNames().empty());
  }
}

TEST(LoadEmitter, EnvmapResolvesItsFileAndDefaults) {
  TempDir dir;
  RgbImage image{4, 2, std::vector<float>(4 * 2 * 3, 0.5f)};
  image.rgb[0] = 7.0f;
  std::filesystem::create_directories(dir.path() / "maps");
  WriteExr(dir.File("maps/sky.exr"), image);
  const std::string path = dir.File("scene.xml");
  {
    const Parsed p = Parse(R"(<emitter type="envmap"><string name="filename" value="maps/sky.exr"/></emitter>)", path);
    const EmitterDesc d = LoadEmitter(p.emitter());
    EXPECT_EQ(d.type, EmitterType::kEnvMap);
    ASSERT_TRUE(d.image);
    EXPECT_EQ(d.image->width, 4);
    EXPECT_EQ(d.image->height, 2);
    EXPECT_EQ(d.image->rgb[0], 7.0f);
    EXPECT_EQ(d.scale, 1.0f);
    EXPECT_EQ(d.to_world.matrix().m, Matrix4::Identity().m);
    EXPECT_TRUE(p.emitter().properties.UnreadNames().empty());
  }
  {
    const Parsed p = Parse(R"(<emitter type="envmap"><string name="filename" value="maps/sky.exr"/>
      <float name="scale" value="2.5"/><transform name="toWorld"><rotate axis="0 1 0" angle="30"/></transform></emitter>)",
                           path);
    const EmitterDesc d = LoadEmitter(p.emitter());
    EXPECT_EQ(d.scale, 2.5f);
    EXPECT_NEAR(d.to_world.matrix()(0, 2), std::sin(30.0 * M_PI / 180.0), 1e-9);
    EXPECT_TRUE(p.emitter().properties.UnreadNames().empty());
  }
}

TEST(LoadEmitter, EnvmapNegativePixelsBecomeZeroWithAWarning) {
  TempDir dir;
  RgbImage image{2, 1, {1, -0.5f, 2, 3, 4, -1e-3f}};
  WriteExr(dir.File("sky.exr"), image);
  const Parsed p =
      Parse(R"(<emitter type="envmap"><string name="filename" value="sky.exr"/></emitter>)", dir.File("scene.xml"));
  const int warnings = WarningCount();
  const EmitterDesc d = LoadEmitter(p.emitter());
  EXPECT_EQ(WarningCount(), warnings + 1);
  EXPECT_EQ(d.image->rgb[1], 0.0f);
  EXPECT_EQ(d.image->rgb[5], 0.0f);
  EXPECT_EQ(d.image->rgb[4], 4.0f);
}

TEST(LoadEmitter, ErrorsNameTheLineAndTheProblem) {
  struct Case {
    std::string xml, expect;
  };
  const Case cases[] = {
      {R"(<emitter type="area"><color name="radiance" value="1 -1 1"/></emitter>)",
       "dir/scene.xml:2:22: area emitter 'radiance' must be finite and non-negative, got (1, -1, 1)"},
      {R"(<emitter type="area"/>)", "dir/scene.xml:2:1"},
      {R"(<emitter type="point"><color name="power" value="1 1 1"/></emitter>)", "position"},
      {R"(<emitter type="point"><point name="position" value="0 0 0"/><color name="power" value="-1 0 0"/></emitter>)",
       "dir/scene.xml:2:61: point emitter 'power' must be finite and non-negative"},
      {R"(<emitter type="distantdisk"><color name="radiance" value="1 1 1"/><float name="thetaA" value="0"/></emitter>)",
       "dir/scene.xml:2:67: distantdisk emitter 'thetaA' must be in (0, 180] degrees"},
      {R"(<emitter type="distantdisk"><color name="radiance" value="1 1 1"/><float name="thetaA" value="180.5"/></emitter>)",
       "must be in (0, 180]"},
      {R"(<emitter type="distantdisk"><color name="radiance" value="1 1 1"/></emitter>)", "thetaA"},
      {R"(<emitter type="distantdisk"><color name="radiance" value="1 1 1"/><float name="thetaA" value="5"/>
<transform name="toWorld"><scale value="2 2 2"/></transform></emitter>)",
       "dir/scene.xml:3:1: distantdisk emitter 'toWorld' must be a rotation (it scales or shears)"},
      {R"(<emitter type="distantdisk"><color name="radiance" value="1 1 1"/><float name="thetaA" value="5"/>
<transform name="toWorld"><scale value="-1 1 1"/></transform></emitter>)",
       "must be a rotation (it mirrors)"},
      {R"(<emitter type="spot"/>)",
       "dir/scene.xml:2:1: unknown emitter type 'spot' (expected area, point, distantdisk or envmap)"},
      {R"(<emitter type="point"><point name="position" value="0 0 0"/><color name="power" value="1 1 1"/>
<bsdf type="diffuse"/></emitter>)",
       "dir/scene.xml:3:1: <bsdf> is not allowed inside <emitter>"},
      {R"(<emitter type="envmap"/>)", "filename"},
      {R"(<emitter type="envmap"><string name="filename" value="nowhere.exr"/></emitter>)",
       "dir/scene.xml:2:24: envmap: dir/nowhere.exr: cannot read EXR"},
  };
  for (const Case& c : cases) {
    const std::string message = LoadError(c.xml);
    EXPECT_NE(message.find(c.expect), std::string::npos) << "for " << c.xml << "\ngot: " << message;
  }
}

TEST(LoadEmitter, EnvmapScaleAndImageErrors) {
  TempDir dir;
  WriteExr(dir.File("sky.exr"), RgbImage{1, 1, {1, 1, 1}});
  testing::WriteFile(dir.File("bad.exr"), "not an exr file");
  const std::string path = dir.File("scene.xml");
  EXPECT_NE(
      LoadError(
          R"(<emitter type="envmap"><string name="filename" value="sky.exr"/><float name="scale" value="-2"/></emitter>)",
          path)
          .find("scene.xml:2:65: envmap emitter 'scale' must be finite and non-negative"),
      std::string::npos);
  const std::string unreadable =
      LoadError(R"(<emitter type="envmap"><string name="filename" value="bad.exr"/></emitter>)", path);
  EXPECT_NE(unreadable.find("scene.xml:2:24: envmap: " + dir.File("bad.exr") + ": cannot read EXR"), std::string::npos)
      << unreadable;
  RgbImage inf{1, 1, {1, std::numeric_limits<float>::infinity(), 1}};
  WriteExr(dir.File("inf.exr"), inf);
  EXPECT_NE(LoadError(R"(<emitter type="envmap"><string name="filename" value="inf.exr"/></emitter>)", path)
                .find("has a non-finite value at pixel (0, 0)"),
            std::string::npos);
  EXPECT_NE(LoadError(R"(<emitter type="envmap"><string name="filename" value="sky.exr"/>
<transform name="toWorld"><matrix value="1 0 0 0  0 1 0 0  0 0 1 0  0 0 0.5 1"/></transform></emitter>)",
                      path)
                .find("scene.xml:3:1: envmap emitter 'toWorld' must be a rotation (it has a projective part)"),
            std::string::npos);
}

}  // namespace
}  // namespace lanes
