// The PLY reader's mesh attributes: Mitsuba 3's grouping of extra vertex and face properties
// into named attributes, its conversion of integer values, the same values from ascii and
// binary bodies, and face values that follow polygons and the zero-area drop.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "core/srgb.h"
#include "geometry/ply_reader.h"
#include "ply_test_util.h"
#include "test_util.h"

namespace lanes {
namespace {

using ply_test::Bytes;
using ply_test::Header;

// Four vertices with a colour (r g b a), a float triple, an r g b triple, a single value, two
// properties of one prefix (ignored: 2 channels), one without a suffix (ignored); faces with
// an integer id and a quad, a triangle and a zero-area triangle.
constexpr const char* kVertexProperties =
    "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\n"
    "property float ny\nproperty float nz\nproperty float s\nproperty float t\nproperty uchar r\n"
    "property uchar g\nproperty uchar b\nproperty uchar a\nproperty float flow_x\nproperty float flow_y\n"
    "property float flow_z\nproperty float tint_r\nproperty float tint_g\nproperty float tint_b\n"
    "property float heat_0\nproperty float pair_1\nproperty float pair_2\nproperty float intensity\n";
constexpr const char* kFaceProperties =
    "element face 3\nproperty short id_x\nproperty list uchar int vertex_indices\n";

const float kPositions[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};

std::string AsciiFile() {
  std::string text = Header("ascii", std::string(kVertexProperties) + kFaceProperties);
  for (int i = 0; i < 4; ++i) {
    for (float c : kPositions[i]) text += std::to_string(c) + " ";
    text += "0 0 1 0.5 0.5 " + std::to_string(60 * i) + " 255 0 128 " + std::to_string(i) + " " +
            std::to_string(2 * i) + " " + std::to_string(3 * i) + " 0.25 0.5 0.75 " + std::to_string(i + 0.5) +
            " 7 8 9\n";
  }
  text += "100 4 0 1 2 3\n-200 3 0 1 1\n300 3 0 2 3\n";
  return text;
}

std::string BinaryFile(bool big) {
  Bytes b(big);
  for (int i = 0; i < 4; ++i) {
    for (float c : kPositions[i]) b.Put(c);
    b.Put(0.0f).Put(0.0f).Put(1.0f).Put(0.5f).Put(0.5f);
    b.Put(uint8_t(60 * i)).Put(uint8_t(255)).Put(uint8_t(0)).Put(uint8_t(128));
    b.Put(float(i)).Put(float(2 * i)).Put(float(3 * i)).Put(0.25f).Put(0.5f).Put(0.75f).Put(float(i + 0.5));
    b.Put(7.0f).Put(8.0f).Put(9.0f);
  }
  b.Put(int16_t(100)).Put(uint8_t(4)).Put(int32_t(0)).Put(int32_t(1)).Put(int32_t(2)).Put(int32_t(3));
  b.Put(int16_t(-200)).Put(uint8_t(3)).Put(int32_t(0)).Put(int32_t(1)).Put(int32_t(1));
  b.Put(int16_t(300)).Put(uint8_t(3)).Put(int32_t(0)).Put(int32_t(2)).Put(int32_t(3));
  return Header(big ? "binary_big_endian" : "binary_little_endian", std::string(kVertexProperties) + kFaceProperties) +
         b.str();
}

void ExpectAttributes(const MeshSoA& m) {
  ASSERT_EQ(m.attributes.size(), 5u);
  const char* names[] = {"vertex_color", "vertex_flow", "vertex_tint_color", "vertex_heat", "face_id"};
  const uint32_t channels[] = {4, 3, 3, 1, 1};
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(m.attributes[i].name, names[i]);
    EXPECT_EQ(m.attributes[i].channels, channels[i]) << names[i];
    EXPECT_EQ(m.attributes[i].per_face, i == 4) << names[i];
  }
  const MeshAttribute& color = *m.FindAttribute("vertex_color");
  ASSERT_EQ(color.values.size(), 16u);
  // Integers are divided by their type's largest value, then sRGB-decoded (alpha too).
  for (int i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(color.values[size_t(4 * i)], SrgbToLinear(float(60 * i) * float(1.0 / 255))) << i;
    EXPECT_FLOAT_EQ(color.values[size_t(4 * i + 1)], 1.0f);
    EXPECT_EQ(color.values[size_t(4 * i + 2)], 0.0f);
    EXPECT_NEAR(color.values[size_t(4 * i + 3)], std::pow((128 / 255.0 + 0.055) / 1.055, 2.4), 1e-6);
  }
  const MeshAttribute& flow = *m.FindAttribute("vertex_flow");
  EXPECT_EQ(flow.values[9], 3.0f);
  EXPECT_EQ(flow.values[11], 9.0f);
  EXPECT_EQ(m.FindAttribute("vertex_tint_color")->values[4], 0.5f);  // floats as they are
  EXPECT_EQ(m.FindAttribute("vertex_heat")->values[3], 3.5f);
  // The quad's two triangles share its id; the zero-area triangle and its id are gone.
  ASSERT_EQ(m.TriangleCount(), 3u);
  const MeshAttribute& id = *m.FindAttribute("face_id");
  ASSERT_EQ(id.values.size(), 3u);
  const float id100 = SrgbToLinear(100.0f * float(1.0 / 32767)), id300 = SrgbToLinear(300.0f * float(1.0 / 32767));
  EXPECT_FLOAT_EQ(id.values[0], id100);
  EXPECT_FLOAT_EQ(id.values[1], id100);
  EXPECT_FLOAT_EQ(id.values[2], id300);
  EXPECT_EQ(m.source_triangle[2], 3u);
}

TEST(PlyAttributes, GroupedAndConvertedAsMitsubaDoes) {
  testing::QuietWarnings quiet;
  ExpectAttributes(LoadPlyBytes(AsciiFile(), "a.ply", Transform(), true));
  ExpectAttributes(LoadPlyBytes(BinaryFile(false), "le.ply", Transform(), true));
  ExpectAttributes(LoadPlyBytes(BinaryFile(true), "be.ply", Transform(), true));
  // Unasked, the reader keeps none (and the rest of the mesh is the same).
  const MeshSoA plain = LoadPlyBytes(AsciiFile(), "a.ply");
  EXPECT_TRUE(plain.attributes.empty());
  EXPECT_EQ(plain.TriangleCount(), 3u);
  EXPECT_TRUE(plain.HasUvs());
}

TEST(PlyAttributes, NamesFollowMitsubasRules) {
  testing::QuietWarnings quiet;
  const auto names = [](const std::string& vertex_properties) {
    const std::string text = Header("ascii", "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n" +
                                                 vertex_properties + "element face 1\nproperty list uchar int vertex_indices\n");
    std::string body;
    const size_t extra = size_t(std::count(vertex_properties.begin(), vertex_properties.end(), '\n'));
    for (int i = 0; i < 3; ++i) {
      body += std::to_string(i == 1) + " " + std::to_string(i == 2) + " 0";
      for (size_t k = 0; k < extra; ++k) body += " 1";
      body += "\n";
    }
    const MeshSoA m = LoadPlyBytes(text + body + "3 0 1 2\n", "n.ply", Transform(), true);
    std::string out;
    for (const MeshAttribute& a : m.attributes) out += a.name + ":" + std::to_string(a.channels) + " ";
    return out;
  };
  // red, green, blue (and alpha) stand for r, g, b (and a).
  EXPECT_EQ(names("property uchar red\nproperty uchar green\nproperty uchar blue\n"), "vertex_color:3 ");
  EXPECT_EQ(names("property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"),
            "vertex_color:4 ");
  // Suffix families: 0 1 2 and 1 2 3 as well as x y z; r g b adds _color.
  EXPECT_EQ(names("property float n_0\nproperty float n_1\nproperty float n_2\nproperty float m_1\n"
                  "property float c_r\nproperty float c_g\nproperty float c_b\n"),
            "vertex_n:3 vertex_m:1 vertex_c_color:3 ");
  // Out of sequence, a second run of a used prefix, and two channels are not attributes.
  EXPECT_EQ(names("property float p_x\nproperty float p_z\nproperty float q_x\nproperty float w_x\n"
                  "property float w_y\n"),
            "vertex_q:1 ");
  EXPECT_EQ(names("property float k_x\nproperty float o_x\nproperty float k_y\n"), "vertex_k:1 vertex_o:1 ");
}

TEST(PlyAttributes, BadValuesAreErrorsAtTheirLine) {
  const std::string text = Header("ascii", "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                           "property double heat_x\nelement face 1\n"
                                           "property list uchar int vertex_indices\n");
  testing::ExpectErrorWith([&] { LoadPlyBytes(text + "0 0 0 1\n1 0 0 1e300\n0 1 0 1\n3 0 1 2\n", "bad.ply", Transform(), true); },
                           "bad.ply:13:", "'heat_x' is not a finite single-precision number");
  // Unasked, such a value is not read at all.
  EXPECT_EQ(LoadPlyBytes(text + "0 0 0 1\n1 0 0 1e300\n0 1 0 1\n3 0 1 2\n", "bad.ply").TriangleCount(), 1u);
}

}  // namespace
}  // namespace lanes
