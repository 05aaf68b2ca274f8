// Mitsuba .serialized loading: versions 3 and 4, single and double precision, optional
// normals, uvs and colours, several shapes with shape_index, and broken files.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <limits>
#include <vector>

#include "core/error.h"
#include "geometry/mesh_file.h"
#include "geometry/obj_loader.h"
#include "geometry/serialized_reader.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::ErrorMessage;

constexpr uint32_t kNormals = 0x1, kUvs = 0x2, kColors = 0x8, kFaceNormals = 0x10, kSingle = 0x1000, kDouble = 0x2000;

template <typename T>
void Put(std::string* s, T v) {
  s->append(reinterpret_cast<const char*>(&v), sizeof v);
}

/// One shape's data, before compression.
struct Shape {
  std::vector<double> positions, normals, uvs, colors;
  std::vector<uint32_t> indices;
  uint32_t extra_flags = 0;
  std::string name = "shape";
};

/// A unit quad in z = 0 with its two triangles, offset by `dz`.
Shape Quad(float dz, bool normals, bool uvs) {
  Shape s;
  s.positions = {0, 0, dz, 1, 0, dz, 1, 1, dz, 0, 1, dz};
  if (normals) s.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  if (uvs) s.uvs = {0, 0, 1, 0, 1, 1, 0, 0.25};
  s.indices = {0, 1, 2, 0, 2, 3};
  return s;
}

std::string Payload(const Shape& s, uint16_t version, bool doubles) {
  std::string p;
  const uint32_t flags = (doubles ? kDouble : kSingle) | (s.normals.empty() ? 0 : kNormals) |
                         (s.uvs.empty() ? 0 : kUvs) | (s.colors.empty() ? 0 : kColors) | s.extra_flags;
  Put(&p, flags);
  if (version == 4) p += s.name + '\0';
  Put(&p, uint64_t(s.positions.size() / 3));
  Put(&p, uint64_t(s.indices.size() / 3));
  for (const auto* array : {&s.positions, &s.normals, &s.uvs, &s.colors})
    for (double v : *array) doubles ? Put(&p, v) : Put(&p, float(v));
  for (uint32_t i : s.indices) Put(&p, i);
  return p;
}

std::string Compress(const std::string& raw) {
  uLongf size = compressBound(uLong(raw.size()));
  std::string out(size, '\0');
  EXPECT_EQ(compress(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
                     uLong(raw.size())),
            Z_OK);
  out.resize(size);
  return out;
}

/// A whole file: each shape's header and compressed stream, then the offset table.
std::string File(const std::vector<std::string>& payloads, uint16_t version) {
  std::string file;
  std::vector<uint64_t> offsets;
  for (const std::string& payload : payloads) {
    offsets.push_back(file.size());
    Put(&file, uint16_t(0x041C));
    Put(&file, version);
    file += Compress(payload);
  }
  for (uint64_t o : offsets) version == 4 ? Put(&file, o) : Put(&file, uint32_t(o));
  Put(&file, uint32_t(payloads.size()));
  return file;
}

std::string File(const Shape& s, uint16_t version = 4, bool doubles = false) {
  return File({Payload(s, version, doubles)}, version);
}

MeshSoA Load(const std::string& bytes, uint32_t index = 0, const Transform& t = Transform()) {
  return LoadSerializedBytes(bytes, "m.serialized", index, t);
}
std::string LoadError(const std::string& bytes, uint32_t index = 0) {
  return ErrorMessage([&] { Load(bytes, index); });
}

TEST(SerializedReader, SingleAndDoublePrecisionInBothVersionsMatchObj) {
  Transform t;
  ASSERT_TRUE(Transform::FromMatrix(TranslateMatrix({1, 2, 3}), &t));
  const MeshSoA obj = LoadObjText("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n", "q.obj", t);
  for (uint16_t version : {3, 4}) {
    for (bool doubles : {false, true}) {
      SCOPED_TRACE(std::to_string(version) + (doubles ? " double" : " single"));
      const MeshSoA m = Load(File(Quad(0, false, false), version, doubles), 0, t);
      ASSERT_EQ(m.VertexCount(), obj.VertexCount());
      ASSERT_EQ(m.TriangleCount(), obj.TriangleCount());
      for (size_t i = 0; i < m.VertexCount(); ++i) {
        EXPECT_EQ(m.px[i], obj.px[i]);
        EXPECT_EQ(m.py[i], obj.py[i]);
        EXPECT_EQ(m.pz[i], obj.pz[i]);
      }
      for (size_t k = 0; k < m.TriangleCount(); ++k) {
        EXPECT_EQ(m.i0[k], obj.i0[k]);
        EXPECT_EQ(m.i1[k], obj.i1[k]);
        EXPECT_EQ(m.i2[k], obj.i2[k]);
        EXPECT_EQ(m.source_triangle[k], obj.source_triangle[k]);
      }
      EXPECT_FALSE(m.HasNormals());
      EXPECT_EQ(m.name, "m.serialized (shape 0)");
    }
  }
}

TEST(SerializedReader, DoublePrecisionRoundsToNearestFloat) {
  Shape s = Quad(0, false, false);
  s.positions[0] = 0.1234567890123;
  EXPECT_EQ(Load(File(s, 4, true)).px[0], float(0.1234567890123));
}

TEST(SerializedReader, NormalsUvsAndSkippedColours) {
  for (bool doubles : {false, true}) {
    Shape s = Quad(0, true, true);
    s.colors.assign(12, 0.5);
    s.normals[2] = 3;  // normalised on load
    const MeshSoA m = Load(File(s, 4, doubles));
    ASSERT_TRUE(m.HasNormals());
    ASSERT_TRUE(m.HasUvs());
    EXPECT_FLOAT_EQ(m.nz[0], 1.0f);
    EXPECT_FLOAT_EQ(m.u[1], 1.0f);
    EXPECT_FLOAT_EQ(m.v[3], 0.25f);  // as stored, not flipped
    s.extra_flags = kFaceNormals;
    EXPECT_FALSE(Load(File(s, 4, doubles)).HasNormals());
  }
}

TEST(SerializedReader, ShapeIndexPicksAShapeOfSeveral) {
  for (uint16_t version : {3, 4}) {
    const std::string file = File({Payload(Quad(0, false, false), version, false),
                                   Payload(Quad(5, true, false), version, true),
                                   Payload(Quad(7, false, true), version, false)},
                                  version);
    EXPECT_FLOAT_EQ(Load(file, 0).pz[0], 0.0f);
    const MeshSoA second = Load(file, 1);
    EXPECT_FLOAT_EQ(second.pz[0], 5.0f);
    EXPECT_TRUE(second.HasNormals());
    EXPECT_FLOAT_EQ(Load(file, 2).pz[0], 7.0f);
    EXPECT_TRUE(Load(file, 2).HasUvs());
    const std::string message = LoadError(file, 3);
    EXPECT_EQ(message.rfind("m.serialized", 0), 0u) << message;
    EXPECT_NE(message.find("shape_index 3 is out of range (the file has 3 shapes)"), std::string::npos) << message;
  }
}

TEST(SerializedReader, LoadsFilesWithOptions) {
  testing::TempDir dir;
  testing::WriteFile(dir.File("a.serialized"), File({Payload(Quad(0, true, true), 4, false),
                                                     Payload(Quad(2, true, true), 4, false)},
                                                    4));
  const MeshSoA first = LoadMeshFile(dir.File("a.serialized"));
  EXPECT_FLOAT_EQ(first.pz[0], 0.0f);
  const MeshSoA second = LoadSerialized(dir.File("a.serialized"), 1, Transform(), MeshOptions{.flip_normals = true});
  EXPECT_FLOAT_EQ(second.pz[0], 2.0f);
  EXPECT_FLOAT_EQ(second.nz[0], -1.0f);
  EXPECT_EQ(second.i1[0], 2u);
  EXPECT_NE(ErrorMessage([&] { LoadSerialized(dir.File("none.serialized")); }).find(dir.File("none.serialized")),
            std::string::npos);
}

TEST(SerializedReader, RejectsBrokenFiles) {
  const std::string good = File(Quad(0, true, false));
  ASSERT_EQ(LoadError(good), "");
  struct Case {
    std::string file, phrase;
  };
  std::string bad_magic = good, bad_version = good;
  bad_magic[0] = 'x';
  bad_version[2] = 5;
  std::string corrupt = good;
  for (size_t i = 12; i < 20; ++i) corrupt[i] = char(corrupt[i] ^ 0x5a);
  Shape bad_index = Quad(0, false, false);
  bad_index.indices[4] = 4;
  Shape nan = Quad(0, false, false);
  nan.positions[4] = std::numeric_limits<double>::quiet_NaN();
  Shape nan_normal = Quad(0, true, false);
  nan_normal.normals[0] = std::numeric_limits<double>::infinity();
  std::string longer = Payload(Quad(0, false, false), 4, false) + "more";
  std::string shorter = Payload(Quad(0, false, false), 4, false);
  shorter.resize(shorter.size() - 4);
  // Counts claiming far more than the compressed bytes can hold.
  std::string huge = Payload(Quad(0, false, false), 4, false);
  const uint64_t many = uint64_t(1) << 31;
  std::memcpy(huge.data() + 4 + 6, &many, 8);
  const std::vector<Case> cases = {
      {"", "not a Mitsuba .serialized file (bad magic number)"},
      {bad_magic, "bad magic number"},
      {bad_version, "unsupported .serialized format version 5"},
      {good.substr(0, good.size() - 30), "m.serialized (shape 0): truncated"},
      {corrupt, "m.serialized (shape 0): corrupt zlib stream"},
      {File(bad_index), "triangle 1: vertex index 4 is out of range (the shape has 4 vertices)"},
      {File(nan), "position of vertex 1 is not a finite single-precision number"},
      {File(nan_normal), "normal of vertex 0 is not a finite"},
      {File({longer}, 4), "holds more data than its vertex and triangle counts describe"},
      {File({shorter}, 4), "truncated: the compressed data ends inside the triangle indices"},
      {File({huge}, 4), "need more data than its compressed bytes can hold"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.phrase);
    const std::string message = LoadError(c.file);
    EXPECT_EQ(message.rfind("m.serialized", 0), 0u) << message;
    EXPECT_NE(message.find(c.phrase), std::string::npos) << message;
  }
  // The second shape's own header must repeat the file's.
  const std::string first = Payload(Quad(0, false, false), 4, false);
  std::string two = File({first, first}, 4);
  two[4 + Compress(first).size() + 2] = 3;
  EXPECT_EQ(LoadError(two, 0), "");
  EXPECT_NE(LoadError(two, 1).find("m.serialized (shape 1): the shape does not start with the file's magic number"),
            std::string::npos);
  // A broken table is only an error where the table is needed.
  std::string no_table = good.substr(0, good.size() - 12);
  EXPECT_EQ(LoadError(no_table), "");
  EXPECT_NE(LoadError(no_table, 1).find("offset table"), std::string::npos);
}

TEST(SerializedReader, FuzzSeedsLoad) {
  // The fuzzer's seeds (tools/make_mesh_fuzz_seeds.py) must be meshes, or it starts from nothing.
  size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(LANES_SOURCE_DIR) + "/fuzz/corpus/serialized")) {
    SCOPED_TRACE(entry.path().string());
    EXPECT_GT(LoadSerialized(entry.path().string()).TriangleCount(), 0u);
    ++count;
  }
  EXPECT_GE(count, 4u);
}

}  // namespace
}  // namespace lanes
