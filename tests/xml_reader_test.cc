#include "scene/xml_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "core/transform.h"
#include "scene/value_parsing.h"
#include "test_util.h"

namespace lanes {
namespace {

namespace fs = std::filesystem;

std::unique_ptr<SceneNode> Parse(std::string_view text) { return ParseSceneText(text, "t.xml"); }

// Parsing `text` must throw an Error whose message starts with "t.xml:<where>: " (where is
// "line:column", or empty for a file-level error) and contains `phrase`.
void ExpectParseError(std::string_view text, const std::string& where, const std::string& phrase) {
  const std::string prefix = where.empty() ? "t.xml: " : "t.xml:" + where + ": ";
  testing::ExpectErrorWith([&] { Parse(text); }, prefix, phrase);
}

using testing::QuietWarnings;

// The matrix of `<transform name="t">ops</transform>` in a scene.
Matrix4 TransformOf(const std::string& ops) {
  std::string text = "<scene><transform name=\"t\">" + ops + "</transform></scene>";
  return Parse(text)->properties.GetTransform("t");
}

void ExpectMatrixNear(const Matrix4& actual, const std::vector<double>& expected,
                      double tolerance = 1e-6) {
  ASSERT_EQ(expected.size(), 16u);
  for (int i = 0; i < 16; ++i)
    EXPECT_NEAR(actual.m[i], expected[i], tolerance) << "at row " << i / 4 << " column " << i % 4;
}

// A fresh directory under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "lanes_xml_test_XXXXXX").string();
    char* made = mkdtemp(pattern.data());
    EXPECT_NE(made, nullptr);
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string Write(const std::string& name, const std::string& content) const {
    fs::path file = path_ / name;
    fs::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << content;
    return file.string();
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// ---- Value parsing (no XML) ----

TEST(XmlValueParsingTest, FloatsAndTheirErrors) {
  float f = 0;
  ValueError e;
  EXPECT_TRUE(ParseFloatValue("2.5", &f, &e));
  EXPECT_EQ(f, 2.5f);
  EXPECT_TRUE(ParseFloatValue("  -1e-3 ", &f, &e));
  EXPECT_EQ(f, -1e-3f);
  EXPECT_TRUE(ParseFloatValue("+.5", &f, &e));
  EXPECT_EQ(f, 0.5f);
  EXPECT_TRUE(ParseFloatValue("7", &f, &e));
  EXPECT_EQ(f, 7.f);
  EXPECT_TRUE(ParseFloatValue("1e-60", &f, &e));  // Underflow is zero, as strtof gives.
  EXPECT_EQ(f, 0.f);

  EXPECT_FALSE(ParseFloatValue("abc", &f, &e));
  EXPECT_EQ(e.message, "'abc' is not a number");
  EXPECT_FALSE(ParseFloatValue("1.5x", &f, &e));
  EXPECT_EQ(e.message, "'1.5x' is not a number");
  EXPECT_FALSE(ParseFloatValue("nan", &f, &e));
  EXPECT_EQ(e.message, "'nan' is not a finite number");
  EXPECT_FALSE(ParseFloatValue("-inf", &f, &e));
  EXPECT_EQ(e.message, "'-inf' is not a finite number");
  EXPECT_FALSE(ParseFloatValue("1e39", &f, &e));
  EXPECT_EQ(e.message, "'1e39' is too large for a float");
  EXPECT_FALSE(ParseFloatValue("1e400", &f, &e));
  EXPECT_EQ(e.message, "'1e400' is too large for a float");
  EXPECT_FALSE(ParseFloatValue("+-1", &f, &e));
  EXPECT_FALSE(ParseFloatValue("0x10", &f, &e));
  EXPECT_FALSE(ParseFloatValue("", &f, &e));
  EXPECT_EQ(e.message, "expected a number, found an empty value");
  EXPECT_FALSE(ParseFloatValue("1 2", &f, &e));
  EXPECT_EQ(e.message, "expected one number, found 2");
  EXPECT_FALSE(ParseFloatValue("  zz", &f, &e));
  EXPECT_EQ(e.offset, 2u);
}

TEST(XmlValueParsingTest, Integers) {
  int i = 0;
  ValueError e;
  EXPECT_TRUE(ParseIntegerValue("42", &i, &e));
  EXPECT_EQ(i, 42);
  EXPECT_TRUE(ParseIntegerValue(" -7 ", &i, &e));
  EXPECT_EQ(i, -7);
  EXPECT_TRUE(ParseIntegerValue("+8", &i, &e));
  EXPECT_EQ(i, 8);
  EXPECT_TRUE(ParseIntegerValue("3.0", &i, &e));  // Whole, so accepted.
  EXPECT_EQ(i, 3);
  EXPECT_TRUE(ParseIntegerValue("1e3", &i, &e));
  EXPECT_EQ(i, 1000);
  EXPECT_TRUE(ParseIntegerValue("2147483647", &i, &e));
  EXPECT_EQ(i, 2147483647);
  EXPECT_TRUE(ParseIntegerValue("-2147483648", &i, &e));
  EXPECT_EQ(i, -2147483647 - 1);

  EXPECT_FALSE(ParseIntegerValue("3.5", &i, &e));
  EXPECT_EQ(e.message, "'3.5' is not a whole number");
  EXPECT_FALSE(ParseIntegerValue("2147483648", &i, &e));
  EXPECT_NE(e.message.find("outside the integer range"), std::string::npos) << e.message;
  EXPECT_FALSE(ParseIntegerValue("99999999999", &i, &e));
  EXPECT_NE(e.message.find("outside the integer range"), std::string::npos) << e.message;
  EXPECT_FALSE(ParseIntegerValue("abc", &i, &e));
  EXPECT_EQ(e.message, "'abc' is not an integer");
  EXPECT_FALSE(ParseIntegerValue("nan", &i, &e));
  EXPECT_FALSE(ParseIntegerValue("1 2", &i, &e));
  EXPECT_FALSE(ParseIntegerValue("", &i, &e));
  EXPECT_EQ(e.message, "expected an integer, found an empty value");
}

TEST(XmlValueParsingTest, BooleansAnyCase) {
  bool b = false;
  ValueError e;
  for (const char* t : {"true", "TRUE", "True", "tRuE", " true "}) {
    b = false;
    EXPECT_TRUE(ParseBooleanValue(t, &b, &e)) << t;
    EXPECT_TRUE(b) << t;
  }
  for (const char* t : {"false", "FALSE", "False", "fAlSe"}) {
    b = true;
    EXPECT_TRUE(ParseBooleanValue(t, &b, &e)) << t;
    EXPECT_FALSE(b) << t;
  }
  for (const char* t : {"yes", "1", "0", "", "truee"})
    EXPECT_FALSE(ParseBooleanValue(t, &b, &e)) << t;
  ParseBooleanValue("yes", &b, &e);
  EXPECT_EQ(e.message, "expected true or false, found 'yes'");
}

TEST(XmlValueParsingTest, ListSeparators) {
  Vec3 v;
  ValueError e;
  for (const char* t :
       {"1,2,3", "1 2 3", "1, 2, 3", " 1 ,\t2\n,3 ", "1,,2,,3", "1\r\n2\r\n3", ",1,2,3,"}) {
    v = Vec3();
    EXPECT_TRUE(ParseVec3Value(t, &v, &e)) << t << ": " << e.message;
    EXPECT_EQ(v, Vec3(1, 2, 3)) << t;
  }
  EXPECT_FALSE(ParseVec3Value("1 2", &v, &e));
  EXPECT_EQ(e.message, "expected 3 numbers, found 2");
  EXPECT_FALSE(ParseVec3Value("1 2 3 4", &v, &e));
  EXPECT_EQ(e.message, "expected 3 numbers, found 4");
  EXPECT_FALSE(ParseVec3Value("1; 2; 3", &v, &e));
  EXPECT_FALSE(ParseVec3Value("1, q, 3", &v, &e));
  EXPECT_EQ(e.message, "'q' is not a number");
  EXPECT_EQ(e.offset, 3u);

  std::vector<ValueToken> tokens = SplitValueList(" a,bb  c ");
  ASSERT_EQ(tokens.size(), 3u);
  EXPECT_EQ(tokens[1].text, "bb");
  EXPECT_EQ(tokens[1].offset, 3u);
  EXPECT_EQ(tokens[2].offset, 7u);
}

// ---- Structure ----

TEST(XmlReaderTest, EveryPropertyTag) {
  auto root = Parse(R"xml(<scene>
  <boolean name="b" value="TRUE"/>
  <integer name="i" value="-42"/>
  <float name="f" value="2.5e-1"/>
  <string name="s" value=" a b &amp; c "/>
  <point name="p" value="1, 2, 3"/>
  <vector name="v" value="4 5 6"/>
  <color name="c" value="0.1,0.2 ,0.3"/>
  <transform name="t">
    <translate value="1 2 3"/>
  </transform>
</scene>
)xml");
  const PropertyList& p = root->properties;
  EXPECT_EQ(p.size(), 8u);
  EXPECT_EQ(p.TypeOf("b"), PropertyType::kBoolean);
  EXPECT_TRUE(p.GetBoolean("b"));
  EXPECT_EQ(p.GetInteger("i"), -42);
  EXPECT_EQ(p.GetFloat("f"), 0.25f);
  EXPECT_EQ(p.GetString("s"), " a b & c ");  // Strings are kept exactly.
  EXPECT_EQ(p.TypeOf("p"), PropertyType::kPoint);
  EXPECT_EQ(p.GetPoint("p"), Vec3(1, 2, 3));
  EXPECT_EQ(p.TypeOf("v"), PropertyType::kVector);
  EXPECT_EQ(p.GetVector("v"), Vec3(4, 5, 6));
  EXPECT_EQ(p.TypeOf("c"), PropertyType::kColor);
  EXPECT_EQ(p.GetColor("c"), Vec3(0.1f, 0.2f, 0.3f));
  ExpectMatrixNear(p.GetTransform("t"), {1, 0, 0, 1, 0, 1, 0, 2, 0, 0, 1, 3, 0, 0, 0, 1}, 0);
  EXPECT_EQ(p.LocationOf("i").ToString(), "t.xml:3:3");
  EXPECT_EQ(p.LocationOf("t").ToString(), "t.xml:9:3");
}

TEST(XmlReaderTest, TreeTagsTypesLocationsAndOrder) {
  auto root = Parse(R"xml(<?xml version="1.0" encoding="utf-8"?>
<!-- A Nori scene -->
<scene>
  <integrator type="normals"/>
  <camera type="perspective">
    <float name="fov" value="30"/>
    <rfilter type="gaussian"/>
  </camera>
  <mesh type="obj">
    <string name="filename" value="bunny.obj"/>
    <bsdf type="diffuse"/>
    <emitter type="area"><color name="radiance" value="1 1 1"/></emitter>
  </mesh>
  <sampler type="independent"/>
</scene>
)xml");
  EXPECT_EQ(root->tag, "scene");
  EXPECT_EQ(root->type, "scene");
  EXPECT_EQ(root->location.ToString(), "t.xml:3:1");
  EXPECT_EQ(root->base_directory, ".");
  EXPECT_TRUE(root->properties.empty());
  ASSERT_EQ(root->children.size(), 4u);
  const SceneNode& integrator = *root->children[0];
  const SceneNode& camera = *root->children[1];
  const SceneNode& mesh = *root->children[2];
  const SceneNode& sampler = *root->children[3];
  EXPECT_EQ(integrator.tag, "integrator");
  EXPECT_EQ(integrator.type, "normals");
  EXPECT_EQ(integrator.location.ToString(), "t.xml:4:3");
  EXPECT_EQ(camera.tag, "camera");
  EXPECT_EQ(camera.type, "perspective");
  EXPECT_EQ(camera.properties.GetFloat("fov"), 30.f);
  ASSERT_EQ(camera.children.size(), 1u);
  EXPECT_EQ(camera.children[0]->tag, "rfilter");
  EXPECT_EQ(camera.children[0]->location.ToString(), "t.xml:7:5");
  EXPECT_EQ(mesh.type, "obj");
  EXPECT_EQ(mesh.properties.GetString("filename"), "bunny.obj");
  ASSERT_EQ(mesh.children.size(), 2u);
  EXPECT_EQ(mesh.children[0]->tag, "bsdf");
  EXPECT_EQ(mesh.children[1]->tag, "emitter");
  EXPECT_EQ(mesh.children[1]->type, "area");
  EXPECT_EQ(mesh.children[1]->location.ToString(), "t.xml:12:5");
  EXPECT_EQ(mesh.children[1]->properties.GetColor("radiance"), Vec3(1, 1, 1));
  EXPECT_EQ(mesh.children[1]->properties.LocationOf("radiance").ToString(), "t.xml:12:26");
  EXPECT_EQ(sampler.tag, "sampler");
  EXPECT_EQ(mesh.properties.object_location().ToString(), "t.xml:9:3");
  // Properties stay with their own object.
  EXPECT_FALSE(root->properties.Has("fov"));
  EXPECT_FALSE(mesh.properties.Has("radiance"));
}

TEST(XmlReaderTest, AllObjectTagsAndTestRoot) {
  auto root = Parse(R"xml(<test type="ttest">
  <scene type="scene"><medium type="homogeneous"><phase type="iso"/></medium></scene>
  <bsdf type="diffuse"/>
</test>)xml");
  EXPECT_EQ(root->tag, "test");
  EXPECT_EQ(root->type, "ttest");
  ASSERT_EQ(root->children.size(), 2u);
  EXPECT_EQ(root->children[0]->type, "scene");
  EXPECT_EQ(root->children[0]->children[0]->tag, "medium");
  EXPECT_EQ(root->children[0]->children[0]->children[0]->tag, "phase");
  EXPECT_EQ(root->children[1]->tag, "bsdf");
  EXPECT_TRUE(IsObjectTag("rfilter"));
  EXPECT_FALSE(IsObjectTag("float"));
  EXPECT_TRUE(IsPropertyTag("transform"));
  EXPECT_FALSE(IsPropertyTag("translate"));
}

TEST(XmlReaderTest, BaseDirectoryFromPath) {
  EXPECT_EQ(ParseSceneText("<scene/>", "scenes/cbox/cbox.xml")->base_directory, "scenes/cbox");
  auto root = ParseSceneText("<scene><mesh type='obj'/></scene>", "/abs/dir/s.xml");
  EXPECT_EQ(root->base_directory, "/abs/dir");
  EXPECT_EQ(root->children[0]->base_directory, "/abs/dir");
  EXPECT_EQ(root->location.file, "/abs/dir/s.xml");
}

TEST(XmlReaderTest, BooleansCaseInsensitiveInXml) {
  auto root = Parse(R"xml(<scene>
  <boolean name="a" value="True"/><boolean name="b" value="FALSE"/><boolean name="c" value="tRUE"/>
</scene>)xml");
  EXPECT_TRUE(root->properties.GetBoolean("a"));
  EXPECT_FALSE(root->properties.GetBoolean("b"));
  EXPECT_TRUE(root->properties.GetBoolean("c"));
  ExpectParseError("<scene>\n  <boolean name=\"a\" value=\"yes\"/></scene>", "2:28",
                   "invalid value of boolean property 'a': expected true or false, found 'yes'");
}

TEST(XmlReaderTest, NumberSeparatorsInXml) {
  auto root = Parse(R"xml(<scene>
  <point name="a" value="1,2,3"/>
  <point name="b" value="1 2 3"/>
  <point name="c" value=" 1 ,  2 ,3 "/>
  <point name="d" value="1
                         2	3"/>
</scene>)xml");
  for (const char* n : {"a", "b", "c", "d"})
    EXPECT_EQ(root->properties.GetPoint(n), Vec3(1, 2, 3)) << n;
}

TEST(XmlReaderTest, CommentsTextAndProcessingInstructionsAreSkipped) {
  QuietWarnings quiet;
  int before = WarningCount();
  auto root = Parse(R"xml(<?xml version="1.0"?>
<!DOCTYPE scene>
<?some-tool hint?>
<scene>
  <!-- <float name="commented" value="1"/> -->
  <![CDATA[   ]]>
  <float name="x" value="1"/>
</scene>)xml");
  EXPECT_EQ(root->properties.size(), 1u);
  EXPECT_EQ(WarningCount(), before);  // Whitespace is not worth a warning.

  // Real text means nothing in the format: skipped, with a warning.
  auto with_text = Parse("<scene>stray<float name=\"x\" value=\"1\">2</float></scene>");
  EXPECT_EQ(with_text->properties.GetFloat("x"), 1.f);
  EXPECT_EQ(WarningCount(), before + 2);
}

TEST(XmlReaderTest, DuplicatePropertyWarnsLastWins) {
  QuietWarnings quiet;
  int before = WarningCount();
  auto root = Parse(R"xml(<scene>
  <float name="x" value="1"/>
  <float name="x" value="2"/>
</scene>)xml");
  EXPECT_EQ(WarningCount(), before + 1);
  EXPECT_EQ(root->properties.GetFloat("x"), 2.f);
  EXPECT_EQ(root->properties.LocationOf("x").ToString(), "t.xml:3:3");
}

TEST(XmlReaderTest, GettersReportFileLocations) {
  auto root = Parse(R"xml(<scene>
  <camera type="perspective">
    <string name="fov" value="wide"/>
  </camera>
</scene>)xml");
  const PropertyList& camera = root->children[0]->properties;
  EXPECT_THROW(
      {
        try {
          camera.GetFloat("fov", 30.f);
        } catch (const Error& e) {
          EXPECT_STREQ(e.what(), "t.xml:3:5: property 'fov' is a string, expected a float");
          throw;
        }
      },
      Error);
  EXPECT_THROW(
      {
        try {
          camera.GetInteger("width");
        } catch (const Error& e) {
          EXPECT_STREQ(e.what(),
                       "t.xml:2:3: missing required property 'width' (integer) on "
                       "<camera type=\"perspective\">");
          throw;
        }
      },
      Error);
  EXPECT_EQ(camera.UnreadNames(), (std::vector<std::string>{"fov"}));
}

TEST(XmlReaderTest, ColumnsCountCharactersAndLinesHandleCrLf) {
  // 'é' is two bytes but one column (byte counting would say 37); a BOM takes no column.
  ExpectParseError("<scene><string name=\"s\" value=\"\xC3\xA9\"/><foo/></scene>", "1:36",
                   "unknown element <foo>");
  ExpectParseError("\xEF\xBB\xBF<mesh type=\"obj\"/>", "1:1", "root element must be");
  ExpectParseError("<scene>\r\n  <float name=\"x\" value=\"1\"/>\r\n  <foo/>\r\n</scene>\r\n",
                   "3:3", "unknown element <foo>");
}

// ---- Transforms ----

TEST(XmlTransformTest, Translate) {
  ExpectMatrixNear(TransformOf("<translate value='1, -2, 3.5'/>"),
                   {1, 0, 0, 1, 0, 1, 0, -2, 0, 0, 1, 3.5, 0, 0, 0, 1}, 0);
}

TEST(XmlTransformTest, Scale) {
  ExpectMatrixNear(TransformOf("<scale value='2 3 -4'/>"),
                   {2, 0, 0, 0, 0, 3, 0, 0, 0, 0, -4, 0, 0, 0, 0, 1}, 0);
}

TEST(XmlTransformTest, RotateAboutAxes) {
  // Right-handed 90 degree turns: x takes y to z, y takes z to x, z takes x to y.
  ExpectMatrixNear(TransformOf("<rotate angle='90' axis='1 0 0'/>"),
                   {1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1});
  ExpectMatrixNear(TransformOf("<rotate angle='90' axis='0 1 0'/>"),
                   {0, 0, 1, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 0, 1});
  ExpectMatrixNear(TransformOf("<rotate angle='90' axis='0 0 1'/>"),
                   {0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
  // The axis need not be unit length.
  ExpectMatrixNear(TransformOf("<rotate angle='90' axis='0 0 5'/>"),
                   {0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
  // 30 degrees about x: cos 30 = sqrt(3)/2, sin 30 = 1/2.
  const double c = std::sqrt(3.0) / 2;
  ExpectMatrixNear(TransformOf("<rotate angle='30' axis='1 0 0'/>"),
                   {1, 0, 0, 0, 0, c, -0.5, 0, 0, 0.5, c, 0, 0, 0, 0, 1});
}

TEST(XmlTransformTest, RotateAboutArbitraryAxes) {
  // 90 degrees about (0,1,1)/sqrt(2): R = n n^T + [n]x (cos = 0, sin = 1).
  const double k = 1 / std::sqrt(2.0);
  ExpectMatrixNear(TransformOf("<rotate angle='90' axis='0 1 1'/>"),
                   {0, -k, k, 0, k, 0.5, 0.5, 0, -k, 0.5, 0.5, 0, 0, 0, 0, 1});
  // 30 degrees about (1,1,1)/sqrt(3): Rodrigues gives diagonal (1 + 2 cos)/3 = (1 + sqrt 3)/3,
  // and off-diagonal (1 - cos)/3 -+ sin/sqrt(3), i.e. 1/3 and (1 - sqrt 3)/3, cyclically.
  const double s3 = std::sqrt(3.0);
  const double d = (1 + s3) / 3, a = 1.0 / 3, b = (1 - s3) / 3;
  ExpectMatrixNear(TransformOf("<rotate angle='30' axis='1,1,1'/>"),
                   {d, b, a, 0, a, d, b, 0, b, a, d, 0, 0, 0, 0, 1});
}

TEST(XmlTransformTest, MatrixIsRowMajor) {
  ExpectMatrixNear(TransformOf("<matrix value='1 2 3 4, 5 6 7 8, 9 10 11 12, 13 14 15 16'/>"),
                   {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16}, 0);
}

TEST(XmlTransformTest, LookAtWorkedExamples) {
  // Looking from (0,0,5) at the origin with y up: dir = (0,0,-1);
  // left = normalize(cross(up, dir)) = (-1,0,0); newUp = cross(dir, left) = (0,1,0).
  // Columns left, newUp, dir, origin.
  ExpectMatrixNear(TransformOf("<lookat origin='0 0 5' target='0 0 0' up='0 1 0'/>"),
                   {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 5, 0, 0, 0, 1});
  // From (1,2,3) along (1,1,0) with z up and a non-unit up vector: dir = (k,k,0),
  // left = cross((0,0,1), dir) = (-k,k,0), newUp = cross(dir, left) = (0,0,1).
  const double k = 1 / std::sqrt(2.0);
  ExpectMatrixNear(TransformOf("<lookat origin='1 2 3' target='3 4 3' up='0 0 7'/>"),
                   {-k, 0, k, 1, k, 0, k, 2, 0, 1, 0, 3, 0, 0, 0, 1});
}

TEST(XmlTransformTest, CompositionPreMultipliesInDocumentOrder) {
  // translate then scale: S * T, so the translation is scaled too.
  Matrix4 ts = TransformOf("<translate value='1 0 0'/><scale value='2 2 2'/>");
  ExpectMatrixNear(ts, {2, 0, 0, 2, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1}, 0);
  // scale then translate: T * S.
  Matrix4 st = TransformOf("<scale value='2 2 2'/><translate value='1 0 0'/>");
  ExpectMatrixNear(st, {2, 0, 0, 1, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1}, 0);
  EXPECT_NE(ts.m, st.m);

  // Three operations: rotate (z, 90), then scale, then translate = T * S * R.
  Matrix4 three = TransformOf(
      "<rotate angle='90' axis='0 0 1'/><scale value='1 2 3'/><translate value='5 6 7'/>");
  Matrix4 expected =
      TranslateMatrix(Vec3(5, 6, 7)) * ScaleMatrix(Vec3(1, 2, 3)) * RotateMatrix(90, Vec3(0, 0, 1));
  ExpectMatrixNear(three, std::vector<double>(expected.m.begin(), expected.m.end()), 1e-12);
  // By hand: x -> R -> (0,1,0) -> S -> (0,2,0) -> T -> (5,8,7).
  Transform t;
  ASSERT_TRUE(Transform::FromMatrix(three, &t));
  Vec3 p = t.ApplyPoint(Vec3(1, 0, 0));
  EXPECT_NEAR(p.x, 5, 1e-6);
  EXPECT_NEAR(p.y, 8, 1e-6);
  EXPECT_NEAR(p.z, 7, 1e-6);
}

TEST(XmlTransformTest, EmptyTransformIsIdentity) {
  ExpectMatrixNear(TransformOf(""), {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, 0);
  // A singular transform is legal here; the assembler judges it.
  ExpectMatrixNear(TransformOf("<scale value='0 1 1'/>"),
                   {0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, 0);
}

// ---- Errors ----

TEST(XmlReaderErrorTest, FileProblems) {
  TempDir dir;
  std::string missing = (dir.path() / "nope.xml").string();
  EXPECT_THROW(
      {
        try {
          ReadSceneFile(missing);
        } catch (const Error& e) {
          std::string m = e.what();
          EXPECT_EQ(m.rfind(missing + ": cannot read scene file", 0), 0u) << m;
          throw;
        }
      },
      Error);
  EXPECT_THROW(
      {
        try {
          ReadSceneFile(dir.path().string());
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
          throw;
        }
      },
      Error);
  // Too large: checked from the size alone (a sparse file), before reading anything.
  std::string big = dir.Write("big.xml", "<scene/>");
  fs::resize_file(big, kMaxSceneFileBytes + 1);
  EXPECT_THROW(
      {
        try {
          ReadSceneFile(big);
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("over 256 MiB"), std::string::npos) << e.what();
          throw;
        }
      },
      Error);
  std::string empty = dir.Write("empty.xml", "");
  EXPECT_THROW(
      {
        try {
          ReadSceneFile(empty);
        } catch (const Error& e) {
          EXPECT_EQ(std::string(e.what()).rfind(empty + ": the scene file is empty", 0), 0u)
              << e.what();
          throw;
        }
      },
      Error);
}

TEST(XmlReaderErrorTest, ReadsFilesFromDisk) {
  TempDir dir;
  std::string path =
      dir.Write("sub/scene.xml", "<scene>\n  <integer name='n' value='3'/>\n</scene>\n");
  auto root = ReadSceneFile(path);
  EXPECT_EQ(root->properties.GetInteger("n"), 3);
  EXPECT_EQ(root->base_directory, (dir.path() / "sub").string());
  EXPECT_EQ(root->properties.LocationOf("n").ToString(), path + ":2:3");

  std::string bad = dir.Write("bad.xml", "<scene>\n  <flaot name='n' value='3'/>\n</scene>\n");
  EXPECT_THROW(
      {
        try {
          ReadSceneFile(bad);
        } catch (const Error& e) {
          EXPECT_EQ(std::string(e.what()).rfind(bad + ":2:3: unknown element <flaot>", 0), 0u)
              << e.what();
          throw;
        }
      },
      Error);
}

TEST(XmlReaderErrorTest, EmptyAndRootless) {
  ExpectParseError("", "", "empty");
  ExpectParseError("  \n\t ", "", "empty");
  ExpectParseError("<!-- only a comment -->", "", "no root element");
  ExpectParseError("<?xml version=\"1.0\"?>\n", "", "no root element");
}

TEST(XmlReaderErrorTest, MalformedXml) {
  // Closing tag that does not match the open <float>.
  ExpectParseError("<scene>\n  <float name=\"a\" value=\"1\">\n</scene>", "3:3",
                   "malformed XML: Start-end tags mismatch (this closing tag does not match");
  // Truncated file.
  ExpectParseError(
      "<scene>\n  <mesh type=\"obj\">\n", "3:1",
      "malformed XML: Start-end tags mismatch (the file ends before every element is closed)");
  // Unterminated attribute value.
  ExpectParseError("<scene>\n  <float name=\"a value=1/>\n</scene>", "2:16",
                   "malformed XML: Error parsing element attribute");
  // Garbage in a tag.
  ExpectParseError("<scene>\n  <float name=\"a\" = />\n</scene>", "2:19", "malformed XML");
  ExpectParseError("<scene>\n  <float name=\"a\" value=\"1\"/>\n  </>\n</scene>", "3:5",
                   "malformed XML: Start-end tags mismatch");
  ExpectParseError(std::string_view("<scene>a\0b</scene>", 18), "1:9", "NUL byte");
}

TEST(XmlReaderErrorTest, RootElement) {
  ExpectParseError("<mesh type=\"obj\"/>", "1:1",
                   "the root element must be <scene> or <test>, found <mesh>");
  ExpectParseError("<?xml version=\"1.0\"?>\n  <float name=\"x\" value=\"1\"/>", "2:3",
                   "found <float>");
  ExpectParseError("<scene/>\n<scene/>", "2:1", "a second root element <scene>");
  ExpectParseError("<scene type=\"foo\"/>", "1:14", "<scene> has type 'foo'");
  ExpectParseError("<scene type=\"\"/>", "1:14", "<scene> has type ''");
  ExpectParseError("<test/>", "1:1", "missing attribute 'type' on <test>");
}

TEST(XmlReaderErrorTest, UnknownElements) {
  ExpectParseError("<scene>\n  <foo/>\n</scene>", "2:3",
                   "unknown element <foo> inside <scene>; expected an object (scene, mesh, bsdf, "
                   "emitter, camera, integrator, sampler, rfilter, test, medium, phase, texture) or a "
                   "property (boolean, integer, float, string, point, vector, color, transform)");
  ExpectParseError(
      "<scene>\n  <mesh type=\"obj\">\n    <Float name=\"x\" value=\"1\"/>\n  </mesh>\n</scene>",
      "3:5", "unknown element <Float> inside <mesh>");
  ExpectParseError("<scene>\n  <translate value=\"1 2 3\"/>\n</scene>", "2:3",
                   "<translate> is a transform operation; it belongs inside <transform>");
  ExpectParseError(
      "<scene><transform name=\"t\">\n  <float name=\"x\" value=\"1\"/></transform></scene>", "2:3",
      "unexpected element <float> inside <transform>; expected translate, scale, "
      "rotate, matrix or lookat");
  ExpectParseError("<scene><transform name=\"t\"><shear value=\"1\"/></transform></scene>", "1:28",
                   "unexpected element <shear> inside <transform>");
  ExpectParseError(
      "<scene>\n  <float name=\"x\" value=\"1\">\n    <mesh type=\"obj\"/>\n  </float>\n</scene>",
      "3:5", "<float> cannot contain elements, found <mesh>");
  ExpectParseError(
      "<scene><string name=\"x\" value=\"1\"><string name=\"y\" value=\"2\"/></string></scene>",
      "1:35", "<string> cannot contain elements, found <string>");
  ExpectParseError(
      "<scene><transform name=\"t\"><translate value=\"1 2 3\"><scale value=\"1 1 1\"/></translate>"
      "</transform></scene>",
      "1:53", "<translate> cannot contain elements, found <scale>");
}

TEST(XmlReaderErrorTest, Attributes) {
  ExpectParseError("<scene>\n  <float name=\"x\" value=\"1\" foo=\"2\"/>\n</scene>", "2:29",
                   "unexpected attribute 'foo' on <float>; expected name, value");
  ExpectParseError("<scene>\n  <float name=\"x\"/>\n</scene>", "2:3",
                   "missing attribute 'value' on <float>; expected name, value");
  ExpectParseError("<scene>\n  <point value=\"1 2 3\"/>\n</scene>", "2:3",
                   "missing attribute 'name' on <point>");
  ExpectParseError("<scene>\n  <float name=\"x\" value=\"1\" name=\"y\"/>\n</scene>", "2:29",
                   "attribute 'name' given twice on <float>");
  ExpectParseError("<scene>\n  <float name=\"\" value=\"1\"/>\n</scene>", "2:16",
                   "empty property name on <float>");
  ExpectParseError("<scene>\n  <float name=\"  \" value=\"1\"/>\n</scene>", "2:16",
                   "empty property name on <float>");
  ExpectParseError("<scene>\n  <mesh/>\n</scene>", "2:3",
                   "missing attribute 'type' on <mesh>; expected type");
  ExpectParseError("<scene>\n  <mesh type=\"\"/>\n</scene>", "2:15", "empty type on <mesh>");
  ExpectParseError("<scene>\n  <bsdf type=\"diffuse\" name=\"b\"/>\n</scene>", "2:24",
                   "unexpected attribute 'name' on <bsdf>; expected type");
  ExpectParseError("<scene foo=\"1\"/>", "1:8", "unexpected attribute 'foo' on <scene>");
  ExpectParseError("<scene><transform name=\"t\" value=\"1\"/></scene>", "1:28",
                   "unexpected attribute 'value' on <transform>; expected name");
  ExpectParseError("<scene><transform><translate value=\"1 2 3\"/></transform></scene>", "1:8",
                   "missing attribute 'name' on <transform>");
  ExpectParseError("<scene><transform name=\"t\"><translate v=\"1 2 3\"/></transform></scene>",
                   "1:39", "unexpected attribute 'v' on <translate>; expected value");
  ExpectParseError("<scene><transform name=\"t\"><rotate angle=\"9\"/></transform></scene>", "1:28",
                   "missing attribute 'axis' on <rotate>; expected angle, axis");
  ExpectParseError(
      "<scene><transform name=\"t\"><lookat origin=\"0 0 0\" up=\"0 1 0\"/></transform></scene>",
      "1:28", "missing attribute 'target' on <lookat>; expected origin, target, up");
  ExpectParseError("<scene><transform name=\"t\"><matrix/></transform></scene>", "1:28",
                   "missing attribute 'value' on <matrix>");
  ExpectParseError("<scene><transform name=\"t\"><scale/></transform></scene>", "1:28",
                   "missing attribute 'value' on <scale>");
}

TEST(XmlReaderErrorTest, Values) {
  // Columns point at the offending number inside the value.
  ExpectParseError("<scene>\n  <point name=\"p\" value=\"1, x, 3\"/>\n</scene>", "2:29",
                   "invalid value of point property 'p': 'x' is not a number");
  // With an entity before it the value was rewritten, so the column is the value's start.
  ExpectParseError("<scene>\n  <point name=\"p\" value=\"&#49;, x, 3\"/>\n</scene>", "2:26",
                   "'x' is not a number");
  ExpectParseError("<scene>\n  <color name=\"c\" value=\"1 2\"/>\n</scene>", "2:26",
                   "invalid value of color property 'c': expected 3 numbers, found 2");
  ExpectParseError("<scene>\n  <vector name=\"v\" value=\"1 2 3 4\"/>\n</scene>", "2:27",
                   "invalid value of vector property 'v': expected 3 numbers, found 4");
  ExpectParseError("<scene>\n  <float name=\"fov\" value=\"nan\"/>\n</scene>", "2:28",
                   "invalid value of float property 'fov': 'nan' is not a finite number");
  ExpectParseError("<scene>\n  <float name=\"fov\" value=\"1e40\"/>\n</scene>", "2:28",
                   "'1e40' is too large for a float");
  ExpectParseError("<scene>\n  <float name=\"fov\" value=\"30deg\"/>\n</scene>", "2:28",
                   "'30deg' is not a number");
  ExpectParseError("<scene>\n  <float name=\"fov\" value=\"\"/>\n</scene>", "2:28",
                   "expected a number, found an empty value");
  ExpectParseError("<scene>\n  <integer name=\"n\" value=\"3.5\"/>\n</scene>", "2:28",
                   "invalid value of integer property 'n': '3.5' is not a whole number");
  ExpectParseError("<scene>\n  <integer name=\"n\" value=\"4294967296\"/>\n</scene>", "2:28",
                   "outside the integer range");
  ExpectParseError("<scene>\n  <integer name=\"n\" value=\"many\"/>\n</scene>", "2:28",
                   "'many' is not an integer");
  ExpectParseError("<scene><transform name=\"t\"><translate value=\"1 2\"/></transform></scene>",
                   "1:46", "invalid 'value' of <translate>: expected 3 numbers, found 2");
  ExpectParseError("<scene><transform name=\"t\"><scale value=\"1 inf 1\"/></transform></scene>",
                   "1:44", "invalid 'value' of <scale>: 'inf' is not a finite number");
  ExpectParseError(
      "<scene><transform name=\"t\"><rotate angle=\"ninety\" axis=\"1 0 0\"/></transform></scene>",
      "1:43", "invalid 'angle' of <rotate>: 'ninety' is not a number");
  ExpectParseError(
      "<scene><transform name=\"t\"><rotate angle=\"90\" axis=\"1 0\"/></transform></scene>",
      "1:53", "invalid 'axis' of <rotate>: expected 3 numbers, found 2");
  ExpectParseError(
      "<scene><transform name=\"t\"><matrix value=\"1 2 3 4 5 6 7 8 9 10 11 12 13 14 "
      "15\"/></transform></scene>",
      "1:43", "invalid 'value' of <matrix>: expected 16 numbers, found 15");
  ExpectParseError(
      "<scene><transform name=\"t\"><lookat origin=\"0 0 0\" target=\"0 0 1\" up=\"0 1 "
      "z\"/></transform></scene>",
      "1:74", "invalid 'up' of <lookat>: 'z' is not a number");
}

TEST(XmlReaderErrorTest, DegenerateTransformOperations) {
  ExpectParseError(
      "<scene><transform name=\"t\"><rotate angle=\"90\" axis=\"0, 0, 0\"/></transform></scene>",
      "1:53", "the rotation axis is zero");
  ExpectParseError(
      "<scene><transform name=\"t\">\n  <lookat origin=\"1 2 3\" target=\"1 2 3\" up=\"0 1 "
      "0\"/>\n</transform></scene>",
      "2:34", "lookat target equals origin");
  ExpectParseError(
      "<scene><transform name=\"t\">\n  <lookat origin=\"0 0 0\" target=\"0 0 1\" up=\"0 0 "
      "0\"/>\n</transform></scene>",
      "2:45", "lookat up vector is zero");
  ExpectParseError(
      "<scene><transform name=\"t\">\n  <lookat origin=\"0 0 0\" target=\"0 3 0\" up=\"0 -2 "
      "0\"/>\n</transform></scene>",
      "2:45", "lookat up vector is parallel to the view direction");
}

TEST(XmlReaderErrorTest, NestingDepthIsBounded) {
  std::string deep = "<scene>";
  for (int i = 0; i < 70; ++i) deep += "<bsdf type=\"x\">";
  for (int i = 0; i < 70; ++i) deep += "</bsdf>";
  deep += "</scene>";
  // Object 65 is the first one too deep: 7 + 15 * 63 characters precede it.
  ExpectParseError(deep, "1:" + std::to_string(7 + 15 * 63 + 1),
                   "objects nested more than 64 deep");
}

}  // namespace
}  // namespace lanes
