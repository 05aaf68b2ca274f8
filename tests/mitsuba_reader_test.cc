// The Mitsuba 3 reader: parameters, references, includes, search paths, values, transforms,
// and where its errors point.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "scene/mitsuba_reader.h"
#include "scene/spectrum_rgb.h"
#include "scene/xml_reader.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::ErrorMessage;
using testing::ExpectErrorWith;
using testing::TempDir;
using testing::WriteFile;

std::unique_ptr<SceneNode> Parse(const std::string& body, const SceneDefines& defines = {}) {
  return ParseSceneText("<scene version=\"3.0.0\">\n" + body + "\n</scene>\n", "m.xml", defines);
}

const SceneNode& Child(const SceneNode& node, size_t i) { return *node.children.at(i); }

TEST(MitsubaReader, IsToldApartFromNoriByTheVersion) {
  EXPECT_TRUE(IsMitsubaSceneText("<scene version=\"3.0.0\"></scene>"));
  EXPECT_TRUE(IsMitsubaSceneText("<?xml version=\"1.0\"?>\n<!-- c -->\n<scene version='2.1'/>"));
  EXPECT_FALSE(IsMitsubaSceneText("<?xml version=\"1.0\"?>\n<scene></scene>"));
  EXPECT_FALSE(IsMitsubaSceneText("<test type=\"ttest\"></test>"));
  auto root = Parse("");
  EXPECT_EQ(root->dialect, SceneDialect::kMitsuba3);
  EXPECT_EQ(ParseSceneText("<scene/>", "n.xml")->dialect, SceneDialect::kNori);
}

TEST(MitsubaReader, RefusesOtherVersions) {
  ExpectErrorWith([] { ParseSceneText("<scene version=\"0.6.0\"/>", "old.xml"); }, "old.xml:1:1",
                  "version 0.6.0 is not supported");
  ExpectErrorWith([] { ParseSceneText("<scene version=\"abc\"/>", "v.xml"); }, "v.xml:1:", "not a version");
}

TEST(MitsubaReader, DefaultsAndCommandLineParameters) {
  const std::string body = R"(<default name="spp" value="16"/>
<default name="name_2" value="x"/>
<sampler type="independent"><integer name="sample_count" value="$spp"/><string name="s" value="a$name_2-b"/></sampler>)";
  auto root = Parse(body);
  EXPECT_EQ(Child(*root, 0).properties.GetInteger("sample_count"), 16);
  EXPECT_EQ(Child(*root, 0).properties.GetString("s"), "ax-b");
  auto overridden = Parse(body, {{"spp", "64"}});
  EXPECT_EQ(Child(*overridden, 0).properties.GetInteger("sample_count"), 64);
  // Substitution works in type, id and name attributes too.
  auto typed = Parse(R"(<default name="kind" value="independent"/><sampler type="$kind"/>)");
  EXPECT_EQ(Child(*typed, 0).type, "independent");
}

TEST(MitsubaReader, UnknownParameterIsAnErrorAtItsColumn) {
  ExpectErrorWith([] { Parse(R"(<sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>)"); },
                  "m.xml:2:", "unknown parameter '$spp'");
  // The -D hint names the parameter.
  EXPECT_NE(ErrorMessage([] { Parse(R"(<float name="x" value="$w"/>)"); }).find("-D w="), std::string::npos);
}

TEST(MitsubaReader, RefCopiesTheDeclaredObjectUnderTheRefsName) {
  auto root = Parse(R"(<bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.8"/></bsdf>
<shape type="obj" id="s1"><string name="filename" value="a.obj"/><ref id="white" name="bsdf"/></shape>)");
  ASSERT_EQ(root->children.size(), 2u);
  const SceneNode& shape = Child(*root, 1);
  ASSERT_EQ(shape.children.size(), 1u);
  const SceneNode& bsdf = Child(shape, 0);
  EXPECT_EQ(bsdf.tag, "bsdf");
  EXPECT_EQ(bsdf.id, "white");
  EXPECT_EQ(bsdf.name, "bsdf");
  EXPECT_EQ(bsdf.properties.GetColor("reflectance"), Vec3(0.8f));
}

TEST(MitsubaReader, RefErrors) {
  ExpectErrorWith([] { Parse(R"(<shape type="obj"><ref id="nope"/></shape>)"); }, "m.xml:2:", "unknown id 'nope'");
  ExpectErrorWith([] { Parse(R"(<bsdf type="diffuse" id="a"/><bsdf type="diffuse" id="a"/>)"); }, "m.xml:2:",
                  "already used by the object at m.xml:2:1");
  // Aliases name the same object.
  auto root = Parse(R"(<bsdf type="diffuse" id="a"/><alias id="a" as="b"/><shape type="obj"><ref id="b"/></shape>)");
  EXPECT_EQ(Child(Child(*root, 1), 0).id, "a");
}

TEST(MitsubaReader, IncludesJoinTheIncludingElementAndLoopsAreErrors) {
  TempDir dir;
  WriteFile(dir.File("parts.xml"), R"(<scene version="3.0.0"><bsdf type="diffuse" id="grey"/></scene>)");
  WriteFile(dir.File("main.xml"), R"(<scene version="3.0.0">
  <include filename="parts.xml"/>
  <shape type="obj"><ref id="grey"/></shape>
</scene>)");
  auto root = ReadSceneFile(dir.File("main.xml"));
  ASSERT_EQ(root->children.size(), 2u);
  EXPECT_EQ(Child(*root, 0).id, "grey");
  EXPECT_EQ(Child(*root, 0).location.file, dir.File("parts.xml"));

  WriteFile(dir.File("a.xml"), R"(<scene version="3.0.0"><include filename="b.xml"/></scene>)");
  WriteFile(dir.File("b.xml"), R"(<scene version="3.0.0">
<include filename="a.xml"/></scene>)");
  ExpectErrorWith([&] { ReadSceneFile(dir.File("a.xml")); }, dir.File("b.xml") + ":2:1", "makes a loop");
  WriteFile(dir.File("self.xml"), R"(<scene version="3.0.0"><include filename="self.xml"/></scene>)");
  EXPECT_NE(ErrorMessage([&] { ReadSceneFile(dir.File("self.xml")); }).find("makes a loop"), std::string::npos);
  WriteFile(dir.File("missing.xml"), R"(<scene version="3.0.0"><include filename="none.xml"/></scene>)");
  EXPECT_NE(ErrorMessage([&] { ReadSceneFile(dir.File("missing.xml")); }).find("included at"), std::string::npos);
}

TEST(MitsubaReader, FileNamesResolveAgainstTheSceneAndPathDirectories) {
  TempDir dir;
  std::filesystem::create_directories(dir.File("meshes"));
  WriteFile(dir.File("meshes/m.obj"), testing::kQuadObj);
  WriteFile(dir.File("here.obj"), testing::kQuadObj);
  WriteFile(dir.File("s.xml"), R"(<scene version="3.0.0"><path value="meshes"/>
<shape type="obj"><string name="filename" value="m.obj"/></shape>
<shape type="obj"><string name="filename" value="here.obj"/></shape>
<shape type="obj"><string name="filename" value="gone.obj"/></shape></scene>)");
  auto root = ReadSceneFile(dir.File("s.xml"));
  EXPECT_EQ(Child(*root, 0).properties.GetString("filename"), dir.File("meshes/m.obj"));
  EXPECT_EQ(Child(*root, 1).properties.GetString("filename"), dir.File("here.obj"));
  // Not found anywhere: the scene's directory, so the loader's message names the expected place.
  EXPECT_EQ(Child(*root, 2).properties.GetString("filename"), dir.File("gone.obj"));
}

TEST(MitsubaReader, ValuesOfEveryPropertyKind) {
  auto root = Parse(R"(<emitter type="point">
  <point name="p" x="1" z="3"/><vector name="v" value="1, 2, 3"/><rgb name="c1" value="0.25"/>
  <rgb name="c3" value="0.1 0.2 0.3"/><spectrum name="s" value="0.5"/><boolean name="b" value="true"/>
  <float name="f" value="2.5"/><integer name="i" value="-3"/>
</emitter>)");
  const PropertyList& p = Child(*root, 0).properties;
  EXPECT_EQ(p.GetPoint("p"), Vec3(1, 0, 3));
  EXPECT_EQ(p.GetVector("v"), Vec3(1, 2, 3));
  EXPECT_EQ(p.GetColor("c1"), Vec3(0.25f));
  EXPECT_EQ(p.GetColor("c3"), Vec3(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(p.GetColor("s"), Vec3(0.5f));
  EXPECT_TRUE(p.GetBoolean("b"));
  EXPECT_EQ(p.GetFloat("f"), 2.5f);
  EXPECT_EQ(p.GetInteger("i"), -3);
  // Mitsuba lets a number stand for a colour.
  EXPECT_EQ(p.GetColor("f"), Vec3(2.5f));
  ExpectErrorWith([] { Parse(R"(<emitter type="point"><rgb name="c" value="1 2"/></emitter>)"); }, "m.xml:2:",
                  "one number, or three");
  ExpectErrorWith([] { Parse(R"(<emitter type="point"><spectrum name="c" value="500:1, 400:2"/></emitter>)"); },
                  "m.xml:2:", "wavelengths must increase");
}

TEST(MitsubaReader, SpectraKeepTheirLuminance) {
  // Y is what the sRGB primaries' luminance weights recover (IEC 61966-2-1), and a flat
  // spectrum's Y is its value by the normalisation.
  for (double c : {0.25, 1.0, 3.0}) {
    const SpectrumSample flat[] = {{300, c}, {900, c}};
    const Vec3 rgb = SpectrumToLinearSrgb(flat);
    EXPECT_NEAR(0.2126 * rgb.x + 0.7152 * rgb.y + 0.0722 * rgb.z, c, 2e-3 * c);
  }
  // A spectrum all in the long wavelengths is red.
  const SpectrumSample red[] = {{620, 1}, {700, 1}};
  const Vec3 rgb = SpectrumToLinearSrgb(red);
  EXPECT_GT(rgb.x, 5 * std::fabs(rgb.y));
  EXPECT_GT(rgb.x, 5 * std::fabs(rgb.z));
}

Vec3 Apply(const Matrix4& m, Vec3 p) {
  return Vec3(float(m(0, 0) * p.x + m(0, 1) * p.y + m(0, 2) * p.z + m(0, 3)),
              float(m(1, 0) * p.x + m(1, 1) * p.y + m(1, 2) * p.z + m(1, 3)),
              float(m(2, 0) * p.x + m(2, 1) * p.y + m(2, 2) * p.z + m(2, 3)));
}

void ExpectNear(Vec3 a, Vec3 b) {
  EXPECT_NEAR(a.x, b.x, 1e-5f);
  EXPECT_NEAR(a.y, b.y, 1e-5f);
  EXPECT_NEAR(a.z, b.z, 1e-5f);
}

Matrix4 TransformOf(const std::string& ops) {
  auto root = Parse("<shape type=\"cube\"><transform name=\"to_world\">" + ops + "</transform></shape>");
  return Child(*root, 0).properties.GetTransform("to_world");
}

TEST(MitsubaReader, TransformOperationsApplyInDocumentOrder) {
  // Scale first, then translate: (1,1,1) -> (2,2,2) -> (3,2,2).
  ExpectNear(Apply(TransformOf(R"(<scale value="2"/><translate x="1"/>)"), Vec3(1)), Vec3(3, 2, 2));
  ExpectNear(Apply(TransformOf(R"(<translate x="1"/><scale value="2"/>)"), Vec3(1)), Vec3(4, 2, 2));
  ExpectNear(Apply(TransformOf(R"(<scale x="3"/>)"), Vec3(1)), Vec3(3, 1, 1));
  // 90 degrees about +z (right-handed) takes +x to +y; the x, y, z form names the axis too.
  ExpectNear(Apply(TransformOf(R"(<rotate axis="0, 0, 1" angle="90"/>)"), Vec3(1, 0, 0)), Vec3(0, 1, 0));
  ExpectNear(Apply(TransformOf(R"(<rotate z="1" angle="90"/>)"), Vec3(1, 0, 0)), Vec3(0, 1, 0));
  ExpectNear(Apply(TransformOf(R"(<matrix value="1 0 0 5  0 1 0 6  0 0 1 7  0 0 0 1"/>)"), Vec3(0)), Vec3(5, 6, 7));
  ExpectNear(Apply(TransformOf(R"(<matrix value="0 -1 0  1 0 0  0 0 1"/>)"), Vec3(1, 0, 0)), Vec3(0, 1, 0));
  // lookat: the origin maps to origin, +z to the view direction.
  const Matrix4 look = TransformOf(R"(<lookat origin="1, 2, 3" target="1, 2, 10" up="0, 1, 0"/>)");
  ExpectNear(Apply(look, Vec3(0)), Vec3(1, 2, 3));
  ExpectNear(Apply(look, Vec3(0, 0, 1)), Vec3(1, 2, 4));
  ExpectNear(Apply(look, Vec3(0, 1, 0)), Vec3(1, 3, 3));
  ExpectErrorWith([] { TransformOf(R"(<matrix value="1 2 3"/>)"); }, "m.xml:2:", "expected 16 (4x4) or 9 (3x3)");
  ExpectErrorWith([] { TransformOf(R"(<lookat origin="0,0,0" target="0,1,0" up="0,1,0"/>)"); }, "m.xml:2:",
                  "parallel to the view direction");
  ExpectErrorWith([] { TransformOf(R"(<shear value="1"/>)"); }, "m.xml:2:", "inside <transform>");
}

TEST(MitsubaReader, StructuralErrorsNameTheLine) {
  ExpectErrorWith([] { Parse("<shape/>"); }, "m.xml:2:1", "missing attribute 'type'");
  ExpectErrorWith([] { Parse("<shape type=\"obj\" colour=\"red\"/>"); }, "m.xml:2:", "unexpected attribute 'colour'");
  ExpectErrorWith([] { Parse("<camera type=\"perspective\"/>"); }, "m.xml:2:1", "unknown element <camera>");
  ExpectErrorWith([] { Parse("<float value=\"1\"/>"); }, "m.xml:2:1", "missing attribute 'name'");
  ExpectErrorWith([] { Parse("<float name=\"x\" value=\"one\"/>"); }, "m.xml:2:", "invalid");
  ExpectErrorWith([] { ParseSceneText("<scene version=\"3.0.0\"><shape type=\"obj\">", "t.xml"); }, "t.xml:1:",
                  "malformed XML");
}

}  // namespace
}  // namespace lanes
