// PLY loading, broken files: header errors, truncated or overlong bodies, bad indices and
// non-finite numbers, each rejected with the file, the line or record, and what was wrong.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "geometry/ply_reader.h"
#include "ply_test_util.h"

namespace lanes {
namespace {

using namespace ply_test;

TEST(PlyReader, RejectsBadHeaders) {
  const std::string v = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string f = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  struct Case {
    std::string file, phrase;
  };
  const std::vector<Case> cases = {
      {"plyx\nformat ascii 1.0\nend_header\n", "m.ply:1: not a PLY file"},
      {"ply\nformat ascii 1.0\n" + v + f, "no end_header"},
      {"ply\nformat utf8 1.0\n" + v + f + "end_header\n" + body, "m.ply:2: unknown PLY format 'utf8'"},
      {"ply\nformat ascii 2.0\n" + v + f + "end_header\n" + body, "unsupported PLY version '2.0'"},
      {"ply\n" + v + f + "end_header\n" + body, "no format line"},
      {"ply\nformat ascii 1.0\nproperty float x\n" + v + f + "end_header\n" + body, "m.ply:3: property before any element"},
      {Header("ascii", "element vertex 3\nproperty real x\n" + f) + body, "m.ply:5: unknown property type 'real'"},
      {Header("ascii", "element vertex three\n" + f) + body, "malformed count 'three'"},
      {Header("ascii", v + "property float x\n" + f) + body, "two properties named 'x'"},
      {Header("ascii", v + f + f) + body, "element 'face' is declared twice"},
      {Header("ascii", v + "element face 1\nproperty list float int vertex_indices\n") + body,
       "list count type must be an integer type"},
      {Header("ascii", v + "element face 1\nproperty list uchar float vertex_indices\n") + body,
       "must be a list of integers"},
      {Header("ascii", v + "element face 1\nproperty list uchar int corners\n") + body,
       "no list property 'vertex_indices'"},
      {Header("ascii", "element vertex 3\nproperty float x\nproperty float y\n" + f) + body, "no property 'z'"},
      {Header("ascii", v) + "0 0 0\n1 0 0\n0 1 0\n", "no 'face' or 'tristrips' element"},
      {Header("ascii", f) + "3 0 1 2\n", "no 'vertex' element"},
      {"ply\nformat ascii 1.0\nelement vertex\nend_header\n", "expected 'element <name> <count>'"},
      {"ply\nformat ascii 1.0\nbogus line\nend_header\n", "unknown PLY header line 'bogus'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string message = PlyError(c.file);
    EXPECT_EQ(message.rfind("m.ply", 0), 0u) << message;
    EXPECT_NE(message.find(c.phrase), std::string::npos) << message;
  }
}

TEST(PlyReader, RejectsBrokenAsciiBodiesWithTheirLine) {
  const std::string header = Header("ascii", "element vertex 3\nproperty float x\nproperty float y\n"
                                             "property float z\nelement face 1\n"
                                             "property list uchar int vertex_indices\n");
  // The body starts on line 11.
  struct Case {
    std::string body, phrase;
  };
  const std::vector<Case> cases = {
      {"0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "m.ply:14: truncated file: element 'face' record 0 is incomplete"},
      {"0 0 0\n1 0 0\n", "truncated file: element 'vertex' record 2"},
      {"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n", "m.ply:15: more data after the last element"},
      {"0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "m.ply:14: element 'face' record 0: vertex index 3 is out of range (the file has 3 vertices)"},
      {"0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "vertex index -1 is out of range"},
      {"0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "m.ply:12: element 'vertex' record 1: 'y' is not a finite"},
      {"0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n", "'z' is not a finite"},
      {"0 0 0\n1 0 1e39\n0 1 0\n3 0 1 2\n", "'z' is not a finite single-precision number"},
      {"0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", "m.ply:12: element 'vertex' record 1: 'y' expects a number, got 'zero'"},
      {"0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "needs at least 3 corners, this one has 2"},
      {"0 0 0\n1 0 0\n0 1 0\n300 0 1 2\n", "expects an integer of its type, got '300'"},
      {"0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n", "expects an integer of its type, got '1.5'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.body);
    const std::string message = PlyError(header + c.body);
    EXPECT_NE(message.find(c.phrase), std::string::npos) << message;
  }
  EXPECT_EQ(PlyError(header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\n  \n"), "");  // trailing space is fine
}

TEST(PlyReader, RejectsBrokenBinaryBodiesWithTheirRecord) {
  for (bool big : {false, true}) {
    SCOPED_TRACE(big);
    const std::string good = BinaryPyramid<float, uint8_t, int32_t>(big, "float", "uchar", "int");
    ASSERT_EQ(PlyError(good), "");
    // Truncated in the last face, and in the vertices.
    EXPECT_NE(PlyError(good.substr(0, good.size() - 2)).find("m.ply: truncated file: element 'face' record 4 runs past"),
              std::string::npos);
    const size_t body = good.find("end_header\n") + 11;
    EXPECT_NE(PlyError(good.substr(0, body + 40)).find("element 'vertex' claims 5 records"), std::string::npos);
    EXPECT_NE(PlyError(good + "xyz").find("m.ply: 3 bytes follow the last element"), std::string::npos);
    // A count larger than the data.
    std::string more = good;
    more.replace(more.find("face 5"), 6, "face 6");
    EXPECT_NE(PlyError(more).find("element 'face' record 5 runs past the end"), std::string::npos);
    // An index out of range, a NaN coordinate, a negative list length.
    Bytes b(big);
    for (const auto& p : kPyramid) b.Put(float(p[0])).Put(float(p[1])).Put(float(p[2]));
    const std::string header = good.substr(0, body);
    Bytes faces(big);
    faces.Put(uint8_t(3)).Put(0).Put(1).Put(2).Put(uint8_t(3)).Put(0).Put(7).Put(2);
    std::string bad = header;
    bad.replace(bad.find("face 5"), 6, "face 2");
    EXPECT_NE(PlyError(bad + b.str() + faces.str())
                  .find("m.ply: element 'face' record 1: vertex index 7 is out of range (the file has 5 vertices)"),
              std::string::npos);
    Bytes nan(big);
    for (int i = 0; i < 15; ++i) nan.Put(i == 7 ? std::numeric_limits<float>::quiet_NaN() : float(i));
    EXPECT_NE(PlyError(header + nan.str() + std::string(30, '\0'))
                  .find("m.ply: element 'vertex' record 2: 'y' is not a finite single-precision number"),
              std::string::npos);
  }
  const std::string header = Header("binary_little_endian",
                                    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                    "element face 1\nproperty list char int vertex_indices\n");
  Bytes b(false);
  for (int i = 0; i < 9; ++i) b.Put(float(i == 3 || i == 7));
  b.Put(int8_t(-3)).Put(0).Put(1).Put(2);
  EXPECT_NE(PlyError(header + b.str()).find("list 'vertex_indices' has a negative length"), std::string::npos);
}

TEST(PlyReader, RejectsCoordinatesPastTheWorldLimitAndOnlyDegenerateMeshes) {
  const std::string header = Header("ascii", "element vertex 3\nproperty float x\nproperty float y\n"
                                             "property float z\nelement face 1\n"
                                             "property list uchar int vertex_indices\n");
  EXPECT_NE(PlyError(header + "0 0 0\n1e13 0 0\n0 1 0\n3 0 1 2\n").find("exceed 1e12"), std::string::npos);
  EXPECT_NE(PlyError(header + "0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n").find("only zero-area triangles"), std::string::npos);
}

}  // namespace
}  // namespace lanes
