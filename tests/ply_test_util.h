#pragma once
// What the PLY reader's tests share: a small pyramid as OBJ, ascii and binary PLY, a byte
// writer for either byte order, and mesh comparison.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "core/transform.h"
#include "geometry/mesh_soa.h"
#include "geometry/ply_reader.h"
#include "test_util.h"

namespace lanes::ply_test {

/// A square pyramid: a quad base (fan-split) and four triangles, as OBJ.
inline constexpr const char* kPyramidObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\n"
    "f 1 4 3 2\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n";
inline const double kPyramid[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}};
inline const std::vector<std::vector<int>> kPyramidFaces = {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};

/// Binary PLY bytes in either byte order.
class Bytes {
 public:
  explicit Bytes(bool big_endian) : big_(big_endian) {}
  template <typename T>
  Bytes& Put(T value) {
    char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (big_) std::reverse(b, b + sizeof(T));
    data_.append(b, sizeof(T));
    return *this;
  }
  const std::string& str() const { return data_; }

 private:
  bool big_;
  std::string data_;
};

inline std::string Header(const std::string& format, const std::string& elements) {
  return "ply\nformat " + format + " 1.0\ncomment made by a test\n" + elements + "end_header\n";
}

/// The pyramid as binary PLY with coordinates of type C, list counts of type N, indices of type I.
template <typename C, typename N, typename I>
std::string BinaryPyramid(bool big, const std::string& ctype, const std::string& ntype, const std::string& itype) {
  std::string header = Header(big ? "binary_big_endian" : "binary_little_endian",
                              "element vertex 5\nproperty " + ctype + " x\nproperty " + ctype + " y\nproperty " + ctype +
                                  " z\nelement face 5\nproperty list " + ntype + " " + itype + " vertex_indices\n");
  Bytes b(big);
  for (const auto& p : kPyramid) b.Put(C(p[0])).Put(C(p[1])).Put(C(p[2]));
  for (const auto& f : kPyramidFaces) {
    b.Put(N(f.size()));
    for (int i : f) b.Put(I(i));
  }
  return header + b.str();
}

inline std::string AsciiPyramid() {
  std::string text = Header("ascii", "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                                     "element face 5\nproperty list uchar int vertex_indices\n");
  for (const auto& p : kPyramid)
    text += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
  for (const auto& f : kPyramidFaces) {
    text += std::to_string(f.size());
    for (int i : f) text += " " + std::to_string(i);
    text += "\n";
  }
  return text;
}

inline void ExpectSameMesh(const MeshSoA& a, const MeshSoA& b) {
  ASSERT_EQ(a.VertexCount(), b.VertexCount());
  ASSERT_EQ(a.TriangleCount(), b.TriangleCount());
  for (size_t i = 0; i < a.VertexCount(); ++i) {
    EXPECT_EQ(a.px[i], b.px[i]);
    EXPECT_EQ(a.py[i], b.py[i]);
    EXPECT_EQ(a.pz[i], b.pz[i]);
  }
  for (size_t t = 0; t < a.TriangleCount(); ++t) {
    EXPECT_EQ(a.i0[t], b.i0[t]);
    EXPECT_EQ(a.i1[t], b.i1[t]);
    EXPECT_EQ(a.i2[t], b.i2[t]);
    EXPECT_EQ(a.source_triangle[t], b.source_triangle[t]);
  }
  EXPECT_EQ(a.dropped_degenerate, b.dropped_degenerate);
}

inline MeshSoA Ply(const std::string& bytes, const Transform& t = Transform()) { return LoadPlyBytes(bytes, "m.ply", t); }
inline std::string PlyError(const std::string& bytes) {
  return testing::ErrorMessage([&] { Ply(bytes); });
}

inline Transform Scale(Vec3 s) {
  Transform t;
  EXPECT_TRUE(Transform::FromMatrix(ScaleMatrix(s), &t));
  return t;
}

}  // namespace lanes::ply_test
