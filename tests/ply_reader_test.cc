// PLY loading: ascii and binary of both byte orders against the same mesh as OBJ, every
// property type, normals, uvs, polygons, triangle strips, skipped data, mesh options. Broken
// files are in ply_reader_errors_test.cc.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "core/error.h"
#include "geometry/mesh_file.h"
#include "geometry/obj_loader.h"
#include "geometry/ply_reader.h"
#include "ply_test_util.h"
#include "test_util.h"

namespace lanes {
namespace {

using namespace ply_test;

TEST(PlyReader, AsciiMatchesObj) {
  const MeshSoA obj = LoadObjText(kPyramidObj, "m.obj");
  const MeshSoA ply = Ply(AsciiPyramid());
  EXPECT_EQ(ply.TriangleCount(), 6u);
  ExpectSameMesh(ply, obj);
  EXPECT_EQ(ply.name, "m.ply");
  EXPECT_FALSE(ply.HasNormals());
  EXPECT_FALSE(ply.HasUvs());
  // Windows line ends, in the header and the body.
  std::string crlf;
  for (char c : AsciiPyramid()) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  ExpectSameMesh(Ply(crlf), obj);
}

TEST(PlyReader, BinaryOfEveryByteOrderAndTypeMatchesObj) {
  const Transform t = Scale({2, 3, 4});
  const MeshSoA obj = LoadObjText(kPyramidObj, "m.obj", t);
  for (bool big : {false, true}) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    ExpectSameMesh(Ply(BinaryPyramid<float, uint8_t, int32_t>(big, "float", "uchar", "int"), t), obj);
    ExpectSameMesh(Ply(BinaryPyramid<double, uint16_t, uint32_t>(big, "double", "ushort", "uint"), t), obj);
    ExpectSameMesh(Ply(BinaryPyramid<double, int32_t, int16_t>(big, "float64", "int32", "int16"), t), obj);
    ExpectSameMesh(Ply(BinaryPyramid<float, int8_t, uint8_t>(big, "float32", "int8", "uint8"), t), obj);
    ExpectSameMesh(Ply(BinaryPyramid<float, uint32_t, uint16_t>(big, "float", "uint", "ushort"), t), obj);
  }
}

TEST(PlyReader, DoubleCoordinatesRoundToNearestFloat) {
  const double x = 0.1234567890123;
  std::string header = Header("binary_little_endian",
                              "element vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                              "element face 1\nproperty list uchar int vertex_indices\n");
  Bytes b(false);
  b.Put(x).Put(0.0).Put(0.0).Put(1.0).Put(0.0).Put(0.0).Put(0.0).Put(1.0).Put(0.0);
  b.Put(uint8_t(3)).Put(0).Put(1).Put(2);
  const MeshSoA m = Ply(header + b.str());
  EXPECT_EQ(m.px[0], float(x));
  const MeshSoA a = Ply(Header("ascii", "element vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                                        "element face 1\nproperty list uchar int vertex_indices\n") +
                        "0.1234567890123 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(a.px[0], float(x));
}

TEST(PlyReader, NormalsAndEveryUvNaming) {
  for (const auto& [u, v] : std::vector<std::pair<std::string, std::string>>{
           {"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}}) {
    SCOPED_TRACE(u);
    const std::string text =
        Header("ascii", "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                        "property float nx\nproperty float ny\nproperty float nz\nproperty float " + u +
                            "\nproperty float " + v + "\nelement face 1\nproperty list uchar int vertex_index\n") +
        "0 0 0 0 0 1 0 0\n1 0 0 0 0 1 1 0\n0 1 0 0 0 2 0 0.75\n3 0 1 2\n";
    const MeshSoA m = Ply(text, Scale({1, 1, 4}));
    ASSERT_TRUE(m.HasNormals());
    ASSERT_TRUE(m.HasUvs());
    EXPECT_FLOAT_EQ(m.nz[2], 1.0f);  // inverse transpose, normalised
    EXPECT_FLOAT_EQ(m.pz[2], 0.0f);
    EXPECT_FLOAT_EQ(m.u[1], 1.0f);
    EXPECT_FLOAT_EQ(m.v[2], 0.75f);  // as in the file: Mitsuba's ply plugin does not flip v
  }
  // Only some of nx/ny/nz: no normals.
  const MeshSoA partial = Ply(Header("ascii", "element vertex 3\nproperty float x\nproperty float y\n"
                                              "property float z\nproperty float nx\nelement face 1\n"
                                              "property list uchar int vertex_indices\n") +
                              "0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n");
  EXPECT_FALSE(partial.HasNormals());
}

TEST(PlyReader, TriangleStripsRestartAndKeepOneWinding) {
  // Two strips over a 2x3 grid of vertices in the z = 0 plane, split by a -1.
  const std::string elements =
      "element vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
      "element tristrips 1\nproperty list int int vertex_indices\n";
  const std::vector<int> strip = {0, 3, 1, 4, 2, 5, -1, 0, 3, 4};
  std::string text = Header("ascii", elements) + "0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n" +
                     std::to_string(strip.size());
  for (int i : strip) text += " " + std::to_string(i);
  const MeshSoA a = Ply(text + "\n");
  Bytes b(true);
  for (float p : {0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0}) b.Put(p);
  b.Put(int32_t(strip.size()));
  for (int i : strip) b.Put(int32_t(i));
  const MeshSoA bin = Ply(Header("binary_big_endian", elements) + b.str());
  ExpectSameMesh(a, bin);
  const std::vector<std::array<uint32_t, 3>> expected = {{0, 3, 1}, {1, 3, 4}, {1, 4, 2}, {2, 4, 5}, {0, 3, 4}};
  ASSERT_EQ(a.TriangleCount(), expected.size());
  for (size_t t = 0; t < expected.size(); ++t) {
    EXPECT_EQ((std::array<uint32_t, 3>{a.i0[t], a.i1[t], a.i2[t]}), expected[t]) << t;
    // The first triangle's winding (0, 3, 1) faces -z; every other must too.
    const Vec3 e1 = a.Position(a.i1[t]) - a.Position(a.i0[t]), e2 = a.Position(a.i2[t]) - a.Position(a.i0[t]);
    EXPECT_LT(e1.x * e2.y - e1.y * e2.x, 0.0f) << t;
  }
}

TEST(PlyReader, PolygonsAndTristripsTogether) {
  const MeshSoA m = Ply(Header("ascii", "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                                        "element face 1\nproperty list uchar int vertex_indices\n"
                                        "element tristrips 1\nproperty list int int vertex_indices\n") +
                        "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n4 0 1 3 2\n");
  EXPECT_EQ(m.TriangleCount(), 4u);
}

TEST(PlyReader, SkipsUnknownElementsAndProperties) {
  const MeshSoA plain = Ply(BinaryPyramid<float, uint8_t, int32_t>(false, "float", "uchar", "int"));
  for (bool big : {false, true}) {
    const std::string header = Header(
        big ? "binary_big_endian" : "binary_little_endian",
        "element material 2\nproperty uchar red\nproperty list uint short names\nproperty double shine\n"
        "element vertex 5\nproperty uchar flags\nproperty float x\nproperty list uchar float extra\n"
        "property float y\nproperty double confidence\nproperty float z\n"
        "element face 5\nproperty int id\nproperty list uchar float texcoord\n"
        "property list uchar int vertex_indices\nproperty uchar grey\n"
        "element edge 1\nproperty int vertex1\nproperty int vertex2\n");
    Bytes b(big);
    b.Put(uint8_t(1)).Put(uint32_t(2)).Put(int16_t(7)).Put(int16_t(8)).Put(0.5);
    b.Put(uint8_t(2)).Put(uint32_t(0)).Put(0.25);
    for (const auto& p : kPyramid) {
      b.Put(uint8_t(9)).Put(float(p[0])).Put(uint8_t(2)).Put(1.0f).Put(2.0f).Put(float(p[1])).Put(0.5).Put(float(p[2]));
    }
    int id = 0;
    for (const auto& f : kPyramidFaces) {
      b.Put(int32_t(id++)).Put(uint8_t(2)).Put(0.1f).Put(0.2f).Put(uint8_t(f.size()));
      for (int i : f) b.Put(int32_t(i));
      b.Put(uint8_t(200));
    }
    b.Put(int32_t(0)).Put(int32_t(1));
    ExpectSameMesh(Ply(header + b.str()), plain);
  }
  const std::string ascii =
      Header("ascii", "element material 1\nproperty list uchar int names\nproperty float shine\n"
                      "element vertex 5\nproperty float x\nproperty list uchar float extra\nproperty float y\n"
                      "property float z\nproperty uchar red\nelement face 5\nproperty list uchar int vertex_indices\n"
                      "property int id\n") +
      "2 5 6 0.5\n0 0 0 0 0\n1 2 0.5 0.5 0 0 0\n1 0 1 0 255\n0 0 1 0 0\n0.5 1 9 0.5 1 3\n"
      "4 0 3 2 1 0\n3 0 1 4 1\n3 1 2 4 2\n3 2 3 4 3\n3 3 0 4 4\n";
  ExpectSameMesh(Ply(ascii), plain);
}

TEST(PlyReader, ZeroAreaTrianglesAreDroppedAndCounted) {
  const MeshSoA m = Ply(Header("ascii", "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                                        "element face 2\nproperty list uchar int vertex_indices\n") +
                        "0 0 0\n1 0 0\n2 0 0\n0 1 0\n3 0 1 2\n3 0 1 3\n");
  EXPECT_EQ(m.TriangleCount(), 1u);
  EXPECT_EQ(m.dropped_degenerate, 1u);
  EXPECT_EQ(m.source_triangle[0], 1u);
}

TEST(PlyReader, LoadsFilesAndDispatchesByExtension) {
  testing::TempDir dir;
  testing::WriteFile(dir.File("a.PLY"), BinaryPyramid<float, uint8_t, int32_t>(true, "float", "uchar", "int"));
  testing::WriteFile(dir.File("a.obj"), kPyramidObj);
  testing::WriteFile(dir.File("a.stl"), "solid");
  ExpectSameMesh(LoadMeshFile(dir.File("a.PLY")), LoadMeshFile(dir.File("a.obj")));
  ExpectSameMesh(LoadPly(dir.File("a.PLY")), LoadObj(dir.File("a.obj")));
  EXPECT_TRUE(IsMeshFileName("x.serialized"));
  EXPECT_FALSE(IsMeshFileName("x.stl"));
  testing::ExpectErrorWith([&] { LoadMeshFile(dir.File("a.stl")); }, dir.File("a.stl"), "unknown mesh file type '.stl'");
  testing::ExpectErrorWith([&] { LoadPly(dir.File("missing.ply")); }, dir.File("missing.ply"), "");
}

TEST(PlyReader, MeshOptionsFlipNormalsFaceNormalsAndTexCoords) {
  const std::string text =
      Header("ascii", "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "property float nx\nproperty float ny\nproperty float nz\nproperty float u\nproperty float v\n"
                      "element face 1\nproperty list uchar int vertex_indices\n") +
      "0 0 0 0 0 1 0 0.25\n1 0 0 0 0 1 1 0\n0 1 0 0 0 1 0 1\n3 0 1 2\n";
  testing::TempDir dir;
  testing::WriteFile(dir.File("t.ply"), text);
  const MeshSoA flipped = LoadMeshFile(dir.File("t.ply"), Transform(), MeshOptions{.flip_normals = true});
  EXPECT_EQ((std::array<uint32_t, 3>{flipped.i0[0], flipped.i1[0], flipped.i2[0]}), (std::array<uint32_t, 3>{0, 2, 1}));
  EXPECT_FLOAT_EQ(flipped.nz[0], -1.0f);
  EXPECT_FALSE(LoadMeshFile(dir.File("t.ply"), Transform(), MeshOptions{.face_normals = true}).HasNormals());
  EXPECT_FLOAT_EQ(LoadMeshFile(dir.File("t.ply"), Transform(), MeshOptions{.flip_tex_coords = true}).v[0], 0.75f);
}

TEST(PlyReader, ComputedNormalsAreAngleWeightedAndFlipWithTheWinding) {
  // Vertex 0 has angles of 90 and 45 degrees in two faces facing +z, and 90 in one facing +y.
  const std::string text =
      Header("ascii", "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 3\nproperty list uchar int vertex_indices\n") +
      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n-1 1 0\n3 0 1 2\n3 0 3 1\n3 0 2 4\n";
  MeshSoA m = Ply(text);
  ASSERT_FALSE(m.HasNormals());
  MeshSoA flipped = m;
  ApplyMeshOptions(MeshOptions{.compute_missing_normals = true}, &m);
  ASSERT_TRUE(m.HasNormals());
  const double pi = std::acos(-1.0);
  const double z = pi / 2 + std::atan2(1.0, 1.0), y = pi / 2, len = std::hypot(y, z);
  EXPECT_NEAR(m.nx[0], 0.0, 1e-6);
  EXPECT_NEAR(m.ny[0], y / len, 1e-6);
  EXPECT_NEAR(m.nz[0], z / len, 1e-6);
  EXPECT_NEAR(m.ny[3], 1.0, 1e-6);  // only in the +y face
  EXPECT_NEAR(m.nz[4], 1.0, 1e-6);
  ApplyMeshOptions(MeshOptions{.compute_missing_normals = true, .flip_normals = true}, &flipped);
  EXPECT_NEAR(flipped.nz[0], -z / len, 1e-6);
  EXPECT_EQ(flipped.i1[0], 2u);
  // Normals the file has are kept, and face_normals wins.
  MeshSoA again = m;
  again.nx[0] = 1;
  ApplyMeshOptions(MeshOptions{.compute_missing_normals = true}, &again);
  EXPECT_EQ(again.nx[0], 1.0f);
  ApplyMeshOptions(MeshOptions{.face_normals = true, .compute_missing_normals = true}, &again);
  EXPECT_FALSE(again.HasNormals());
}

TEST(PlyReader, FuzzSeedsLoad) {
  // The fuzzer's seeds (tools/make_mesh_fuzz_seeds.py) must be meshes, or it starts from nothing.
  size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(LANES_SOURCE_DIR) + "/fuzz/corpus/ply")) {
    SCOPED_TRACE(entry.path().string());
    EXPECT_GT(LoadPly(entry.path().string()).TriangleCount(), 0u);
    ++count;
  }
  EXPECT_GE(count, 4u);
}

}  // namespace
}  // namespace lanes
