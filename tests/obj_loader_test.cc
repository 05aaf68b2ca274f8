// OBJ loading: triangulation, index forms, normals, transforms, and every kind of bad file.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "geometry/obj_loader.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::TempDir;
using testing::WriteFile;

MeshSoA LoadText(const TempDir& dir, const std::string& text, const Transform& t = Transform()) {
  const std::string path = dir.File("mesh.obj");
  WriteFile(path, text);
  return LoadObj(path, t);
}

/// The message of the Error that loading `text` throws ("" if it loads).
std::string LoadError(const TempDir& dir, const std::string& text) {
  return testing::ErrorMessage([&] { LoadText(dir, text); });
}

TEST(ObjLoader, QuadIsFanTriangulated) {
  TempDir dir;
  MeshSoA m = LoadText(dir, testing::kQuadObj);
  ASSERT_EQ(m.TriangleCount(), 2u);
  EXPECT_EQ(m.VertexCount(), 4u);
  EXPECT_EQ((std::vector<uint32_t>{m.i0[0], m.i1[0], m.i2[0]}), (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ((std::vector<uint32_t>{m.i0[1], m.i1[1], m.i2[1]}), (std::vector<uint32_t>{0, 2, 3}));
  EXPECT_FALSE(m.HasNormals());
  EXPECT_FALSE(m.HasUvs());
}

TEST(ObjLoader, PentagonFanAndNegativeIndices) {
  TempDir dir;
  MeshSoA m = LoadText(dir, "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf -5 -4 -3 -2 -1\n");
  ASSERT_EQ(m.TriangleCount(), 3u);
  for (uint32_t t = 0; t < 3; ++t) {
    EXPECT_EQ(m.i0[t], 0u);
    EXPECT_EQ(m.i1[t], t + 1);
    EXPECT_EQ(m.i2[t], t + 2);
    EXPECT_EQ(m.source_triangle[t], t);
  }
}

TEST(ObjLoader, AllIndexFormsWithNormalsAndUvs) {
  TempDir dir;
  MeshSoA m = LoadText(dir,
                       "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nvn 0 0 -1\n"
                       "f 1/1/1 2/2/1 3/3/1\nf 1//2 3//2 2//2\n");
  ASSERT_EQ(m.TriangleCount(), 2u);
  // uvs are missing on the second face, so only normals are kept; distinct (v, n) pairs are vertices.
  EXPECT_TRUE(m.HasNormals());
  EXPECT_FALSE(m.HasUvs());
  EXPECT_EQ(m.VertexCount(), 6u);
  EXPECT_FLOAT_EQ(m.Normal(m.i0[0]).z, 1.0f);
  EXPECT_FLOAT_EQ(m.Normal(m.i0[1]).z, -1.0f);
  MeshSoA uv = LoadText(dir, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0.5 1\nf 1/1 2/2 3/3\n");
  ASSERT_TRUE(uv.HasUvs());
  EXPECT_FLOAT_EQ(uv.u[uv.i2[0]], 0.5f);
}

TEST(ObjLoader, TransformAppliesToPointsAndInverseTransposeToNormals) {
  TempDir dir;
  Transform t;
  ASSERT_TRUE(Transform::FromMatrix(TranslateMatrix({1, 2, 3}) * ScaleMatrix({2, 1, 1}), &t));
  // A normal of (1, 1, 0)/√2 under scale (2,1,1) becomes ∝ (1/2, 1, 0).
  MeshSoA m = LoadText(dir, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 1 1 0\nf 1//1 2//1 3//1\n", t);
  EXPECT_FLOAT_EQ(m.px[1], 3.0f);
  EXPECT_FLOAT_EQ(m.py[1], 2.0f);
  EXPECT_FLOAT_EQ(m.pz[1], 3.0f);
  Vec3 n = m.Normal(0);
  EXPECT_NEAR(n.x, 0.5f / std::sqrt(1.25f), 1e-6f);
  EXPECT_NEAR(n.y, 1.0f / std::sqrt(1.25f), 1e-6f);
  EXPECT_NEAR(n.z, 0.0f, 1e-6f);
}

TEST(ObjLoader, DegenerateTrianglesAreDroppedAndCounted) {
  TempDir dir;
  MeshSoA m = LoadText(dir, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\nf 1 1 3\nf 3 2 1\n");
  EXPECT_EQ(m.TriangleCount(), 2u);
  EXPECT_EQ(m.dropped_degenerate, 2u);
  EXPECT_EQ(m.source_triangle, (HugePageVector<uint32_t>{0, 3}));
}

TEST(ObjLoader, TinyTrianglesAreNotDegenerate) {
  TempDir dir;
  MeshSoA m = LoadText(dir, "v 0 0 0\nv 1e-20 0 0\nv 0 1e-20 0\nf 1 2 3\n");
  EXPECT_EQ(m.TriangleCount(), 1u);
}

TEST(ObjLoader, CommentsGroupsAndMaterialsAreIgnored) {
  TempDir dir;
  MeshSoA m = LoadText(dir, "# hi\nmtllib nothing.mtl\no a\ng b\ns 1\nusemtl x\nv 0 0 0\r\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 2\n");
  EXPECT_EQ(m.TriangleCount(), 1u);
}

TEST(ObjLoader, BadFilesAreErrorsNamingTheFile) {
  TempDir dir;
  EXPECT_THROW(LoadObj(dir.File("missing.obj")), Error);
  struct Case { const char* text; const char* expect; };
  const Case cases[] = {
      {"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", ":1: 'v' has a non-finite number 'nan'"},
      {"v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n", ":2: 'v' has a non-finite number"},
      {"v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", ":2: 'v' expects 3 to 7 numbers, got 2"},
      {"v 0 0 0\nv abc 0 0\nv 0 1 0\nf 1 2 3\n", ":2: 'v' expects numbers, got 'abc'"},
      {"v 0 0 0\nv 1e99 0 0\nv 0 1 0\nf 1 2 3\n", "out of float range"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 x\nf 1 2 3\n", ":4: 'vn' expects numbers"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "does not exist"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 -3 -2\n", "does not exist"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//5 2//5 3//5\n", "does not exist"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "malformed OBJ"},
      {"", "no faces"},
      {"hello world\nthis is not a mesh\n", "no faces"},
      {"v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "only zero-area triangles"},
  };
  for (const Case& c : cases) {
    std::string message = LoadError(dir, c.text);
    EXPECT_NE(message.find("mesh.obj"), std::string::npos) << c.text << " -> " << message;
    EXPECT_NE(message.find(c.expect), std::string::npos) << c.text << " -> " << message;
  }
  // Binary garbage with NUL bytes.
  std::string garbage;
  for (int i = 0; i < 4096; ++i) garbage += char((i * 7919) % 256);
  EXPECT_NE(LoadError(dir, garbage).find("NUL"), std::string::npos);
}

TEST(ObjLoader, BigFileParsedInPiecesEqualsSingleParse) {
  // Above 4 MiB a file with absolute indices is parsed in parallel pieces; the same grid
  // written with relative indices must be parsed in one piece. Both must give the same mesh.
  TempDir dir;
  std::string absolute, relative;
  const int n = 420;  // 176,400 vertices, ~350k triangles, > 8 MiB of text
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      std::string v = "v " + std::to_string(x * 0.25) + " " + std::to_string(y * 0.5) + " " +
                      std::to_string((x * 7 + y * 3) % 11 * 0.125) + "\n";
      absolute += v;
      relative += v;
    }
  const int total = n * n;
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const int a = y * n + x + 1, b = a + 1, c = a + n + 1, d = a + n;
      absolute += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
      relative += "f " + std::to_string(a - total - 1) + " " + std::to_string(b - total - 1) + " " +
                  std::to_string(c - total - 1) + " " + std::to_string(d - total - 1) + "\n";
    }
  ASSERT_GT(absolute.size(), size_t(8) << 20);
  WriteFile(dir.File("abs.obj"), absolute);
  WriteFile(dir.File("rel.obj"), relative);
  MeshSoA a = LoadObj(dir.File("abs.obj")), r = LoadObj(dir.File("rel.obj"));
  EXPECT_EQ(a.TriangleCount(), size_t(2 * (n - 1) * (n - 1)));
  EXPECT_EQ(a.px, r.px);
  EXPECT_EQ(a.pz, r.pz);
  EXPECT_EQ(a.i0, r.i0);
  EXPECT_EQ(a.i1, r.i1);
  EXPECT_EQ(a.i2, r.i2);
  EXPECT_EQ(a.source_triangle, r.source_triangle);
}

TEST(ObjLoader, ErrorLineNumbersCountFromTheFileStartInPieces) {
  TempDir dir;
  std::string text;
  for (int i = 0; i < 1200000; ++i) text += "v 1 2 3\n";
  text += "f 1 2 3\nf 1 2 0\n";  // line 1200002: a zero index
  WriteFile(dir.File("big.obj"), text);
  try {
    LoadObj(dir.File("big.obj"));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("big.obj:1200002:"), std::string::npos) << e.what();
  }
}

TEST(ObjLoader, NonFiniteAfterTransformIsAnError) {
  TempDir dir;
  Transform t;
  ASSERT_TRUE(Transform::FromMatrix(ScaleMatrix({1e30f, 1e30f, 1e30f}), &t));
  const std::string path = dir.File("big.obj");
  WriteFile(path, "v 1e20 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n");
  EXPECT_THROW(LoadObj(path, t), Error);
}

}  // namespace
}  // namespace lanes
