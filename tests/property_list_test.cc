#include "scene/property_list.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "test_util.h"

namespace lanes {
namespace {

SourceLocation Loc(int line, int column) { return SourceLocation{"p.xml", line, column}; }

using testing::QuietWarnings;

// Runs `fn`, which must throw lanes::Error whose message starts with `prefix` and contains
// `phrase`.
template <typename Fn>
void ExpectError(Fn fn, const std::string& prefix, const std::string& phrase) {
  testing::ExpectErrorWith(fn, prefix, phrase);
}

TEST(PropertyListTest, SetAndGetEveryType) {
  PropertyList p;
  Matrix4 m;
  m(0, 3) = 7;
  p.SetBoolean("b", true, Loc(1, 1));
  p.SetInteger("i", -3, Loc(2, 1));
  p.SetFloat("f", 0.25f, Loc(3, 1));
  p.SetString("s", "hello", Loc(4, 1));
  p.SetPoint("p", Vec3(1, 2, 3), Loc(5, 1));
  p.SetVector("v", Vec3(4, 5, 6), Loc(6, 1));
  p.SetColor("c", Vec3(0.1f, 0.2f, 0.3f), Loc(7, 1));
  p.SetTransform("t", m, Loc(8, 1));

  EXPECT_TRUE(p.GetBoolean("b"));
  EXPECT_EQ(p.GetInteger("i"), -3);
  EXPECT_EQ(p.GetFloat("f"), 0.25f);
  EXPECT_EQ(p.GetString("s"), "hello");
  EXPECT_EQ(p.GetPoint("p"), Vec3(1, 2, 3));
  EXPECT_EQ(p.GetVector("v"), Vec3(4, 5, 6));
  EXPECT_EQ(p.GetColor("c"), Vec3(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(p.GetTransform("t").m, m.m);

  // The default forms return the stored value when present.
  EXPECT_TRUE(p.GetBoolean("b", false));
  EXPECT_EQ(p.GetInteger("i", 9), -3);
  EXPECT_EQ(p.GetFloat("f", 9.f), 0.25f);
  EXPECT_EQ(p.GetString("s", "x"), "hello");
  EXPECT_EQ(p.GetPoint("p", Vec3(9)), Vec3(1, 2, 3));
  EXPECT_EQ(p.GetVector("v", Vec3(9)), Vec3(4, 5, 6));
  EXPECT_EQ(p.GetColor("c", Vec3(9)), Vec3(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(p.GetTransform("t", Matrix4()).m, m.m);

  EXPECT_EQ(p.size(), 8u);
  EXPECT_EQ(p.TypeOf("c"), PropertyType::kColor);
  EXPECT_EQ(p.LocationOf("s").line, 4);
  EXPECT_EQ((p.Names()), (std::vector<std::string>{"b", "i", "f", "s", "p", "v", "c", "t"}));
}

TEST(PropertyListTest, DefaultsWhenAbsent) {
  PropertyList p;
  EXPECT_TRUE(p.empty());
  EXPECT_FALSE(p.GetBoolean("b", false));
  EXPECT_TRUE(p.GetBoolean("b", true));
  EXPECT_EQ(p.GetInteger("i", 12), 12);
  EXPECT_EQ(p.GetFloat("f", 1.5f), 1.5f);
  EXPECT_EQ(p.GetString("s", "dflt"), "dflt");
  EXPECT_EQ(p.GetPoint("p", Vec3(1, 2, 3)), Vec3(1, 2, 3));
  EXPECT_EQ(p.GetVector("v", Vec3(4, 5, 6)), Vec3(4, 5, 6));
  EXPECT_EQ(p.GetColor("c", Vec3(0.5f)), Vec3(0.5f));
  Matrix4 m;
  m(1, 1) = 3;
  EXPECT_EQ(p.GetTransform("t", m).m, m.m);
  EXPECT_FALSE(p.Has("f"));
}

TEST(PropertyListTest, MissingRequiredNamesObjectLocationAndType) {
  PropertyList p;
  p.set_object_location(Loc(4, 3));
  EXPECT_EQ(p.object_location().line, 4);
  ExpectError([&] { p.GetFloat("fov"); }, "p.xml:4:3: ", "missing required property 'fov' (float)");
  ExpectError([&] { p.GetBoolean("b"); }, "p.xml:4:3: ", "'b' (boolean)");
  ExpectError([&] { p.GetInteger("n"); }, "p.xml:4:3: ", "'n' (integer)");
  ExpectError([&] { p.GetString("filename"); }, "p.xml:4:3: ", "'filename' (string)");
  ExpectError([&] { p.GetPoint("o"); }, "p.xml:4:3: ", "'o' (point)");
  ExpectError([&] { p.GetVector("d"); }, "p.xml:4:3: ", "'d' (vector)");
  ExpectError([&] { p.GetColor("albedo"); }, "p.xml:4:3: ", "'albedo' (color)");
  ExpectError([&] { p.GetTransform("toWorld"); }, "p.xml:4:3: ", "'toWorld' (transform)");

  p.set_object_description("<mesh type=\"obj\">");
  ExpectError([&] { p.GetString("filename"); }, "p.xml:4:3: ",
              "missing required property 'filename' (string) on <mesh type=\"obj\">");
}

TEST(PropertyListTest, WrongTypeNamesPropertyLocation) {
  PropertyList p;
  p.set_object_location(Loc(1, 1));
  p.SetString("fov", "wide", Loc(7, 5));
  p.SetInteger("count", 3, Loc(8, 5));
  p.SetPoint("where", Vec3(0), Loc(9, 5));
  ExpectError([&] { p.GetFloat("fov"); },
              "p.xml:7:5: ", "property 'fov' is a string, expected a float");
  // The default form does not hide a type mistake either.
  ExpectError([&] { p.GetFloat("fov", 30.f); }, "p.xml:7:5: ", "is a string, expected a float");
  ExpectError([&] { p.GetBoolean("count"); },
              "p.xml:8:5: ", "property 'count' is an integer, expected a boolean");
  ExpectError([&] { p.GetVector("where", Vec3(0)); },
              "p.xml:9:5: ", "property 'where' is a point, expected a vector");
  ExpectError([&] { p.GetColor("where"); }, "p.xml:9:5: ", "is a point, expected a color");
  ExpectError([&] { p.GetTransform("where"); }, "p.xml:9:5: ", "expected a transform");
  ExpectError([&] { p.GetString("count"); }, "p.xml:8:5: ", "expected a string");
}

TEST(PropertyListTest, FloatAcceptsIntegerButNotTheReverse) {
  PropertyList p;
  p.SetInteger("fov", 40, Loc(2, 3));
  p.SetFloat("alpha", 0.5f, Loc(3, 3));
  EXPECT_EQ(p.GetFloat("fov"), 40.0f);
  EXPECT_EQ(p.GetFloat("fov", 1.f), 40.0f);
  ExpectError([&] { p.GetInteger("alpha"); },
              "p.xml:3:3: ", "property 'alpha' is a float, expected an integer");
  ExpectError([&] { p.GetInteger("alpha", 1); }, "p.xml:3:3: ", "expected an integer");
}

TEST(PropertyListTest, DuplicateWarnsAndLastValueWins) {
  QuietWarnings quiet;
  PropertyList p;
  p.SetFloat("x", 1.f, Loc(2, 3));
  int before = WarningCount();
  p.SetFloat("x", 2.f, Loc(3, 3));
  EXPECT_EQ(WarningCount(), before + 1);
  EXPECT_EQ(p.GetFloat("x"), 2.f);
  EXPECT_EQ(p.LocationOf("x").line, 3);
  EXPECT_EQ(p.size(), 1u);
  // A second setting may even change the type; the last one still wins.
  p.SetString("x", "s", Loc(4, 3));
  EXPECT_EQ(WarningCount(), before + 2);
  EXPECT_EQ(p.GetString("x"), "s");
  EXPECT_EQ(p.TypeOf("x"), PropertyType::kString);
}

TEST(PropertyListTest, UnreadNamesTracksGetsAndHas) {
  QuietWarnings quiet;
  PropertyList p;
  p.SetFloat("a", 1, Loc(1, 1));
  p.SetFloat("b", 2, Loc(2, 1));
  p.SetFloat("c", 3, Loc(3, 1));
  p.SetFloat("d", 4, Loc(4, 1));
  EXPECT_EQ(p.UnreadNames(), (std::vector<std::string>{"a", "b", "c", "d"}));
  p.GetFloat("a");
  EXPECT_TRUE(p.Has("b"));
  p.GetFloat("d", 0.f);
  EXPECT_EQ(p.UnreadNames(), (std::vector<std::string>{"c"}));
  // LocationOf and TypeOf are bookkeeping, not uses.
  p.LocationOf("c");
  p.TypeOf("c");
  EXPECT_EQ(p.UnreadNames(), (std::vector<std::string>{"c"}));
  // A wrong-type read is not a use either: the property still was not consumed.
  EXPECT_THROW(p.GetString("c"), Error);
  EXPECT_EQ(p.UnreadNames(), (std::vector<std::string>{"c"}));
  // Setting again makes the new value unread until someone reads it.
  p.SetFloat("a", 5, Loc(5, 1));
  EXPECT_EQ(p.UnreadNames(), (std::vector<std::string>{"a", "c"}));
  // Missing names looked up leave no trace.
  EXPECT_FALSE(p.Has("zzz"));
  EXPECT_EQ(p.GetFloat("yyy", 1.f), 1.f);
  EXPECT_EQ(p.UnreadNames(), (std::vector<std::string>{"a", "c"}));
}

TEST(PropertyListTest, LocationOfAbsentThrows) {
  PropertyList p;
  p.set_object_location(Loc(6, 2));
  ExpectError([&] { p.LocationOf("nope"); }, "p.xml:6:2: ", "'nope'");
  EXPECT_THROW(p.TypeOf("nope"), Error);
}

TEST(PropertyListTest, TypeNames) {
  EXPECT_STREQ(PropertyTypeName(PropertyType::kBoolean), "boolean");
  EXPECT_STREQ(PropertyTypeName(PropertyType::kInteger), "integer");
  EXPECT_STREQ(PropertyTypeName(PropertyType::kFloat), "float");
  EXPECT_STREQ(PropertyTypeName(PropertyType::kString), "string");
  EXPECT_STREQ(PropertyTypeName(PropertyType::kPoint), "point");
  EXPECT_STREQ(PropertyTypeName(PropertyType::kVector), "vector");
  EXPECT_STREQ(PropertyTypeName(PropertyType::kColor), "color");
  EXPECT_STREQ(PropertyTypeName(PropertyType::kTransform), "transform");
}

}  // namespace
}  // namespace lanes
