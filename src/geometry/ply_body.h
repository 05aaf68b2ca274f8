#pragma once
// Inside the PLY reader: what the body readers (ascii, binary) need to know about the
// header, and the triangle assembly they share.

#include <cstdint>
#include <string>

#include "core/error.h"
#include "geometry/mesh_soa.h"
#include "geometry/ply_attributes.h"
#include "geometry/ply_header.h"

namespace lanes::ply {

/// Which properties of which elements become mesh data; -1 where absent.
struct MeshLayout {
  const PlyElement* vertex = nullptr;
  int x = -1, y = -1, z = -1, nx = -1, ny = -1, nz = -1, u = -1, v = -1;
  const PlyElement* face = nullptr;
  int face_indices = -1;
  const PlyElement* strips = nullptr;
  int strip_indices = -1;
  /// The properties that fill MeshSoA::attributes (empty unless attributes were asked for).
  std::vector<AttributeSource> vertex_attributes, face_attributes;

  bool HasNormals() const { return nx >= 0; }
  bool HasUvs() const { return u >= 0; }
};

/// What the readers say about one record in messages: "element 'face' record 12".
std::string RecordName(const PlyElement& element, uint64_t record);

/// Appends the triangles of one face or strip to the mesh, checking each index against
/// the vertex count. `location`, `element` and `record` name the record in a thrown Error.
class TriangleAssembler {
 public:
  TriangleAssembler(MeshSoA* mesh, uint64_t vertex_count) : mesh_(mesh), vertex_count_(vertex_count) {}

  /// A polygon of n corners: the fan (c0, ck, ck+1), as OBJ polygons are split.
  void Face(const int64_t* corners, uint64_t n, const SourceLocation& location, const PlyElement& element,
            uint64_t record);
  /// A strip with -1 restarts: triangle k of each run is (ck, ck+1, ck+2), the first two
  /// swapped when k is odd.
  void Strip(const int64_t* corners, uint64_t n, const SourceLocation& location, const PlyElement& element,
             uint64_t record);

 private:
  void Check(int64_t index, const SourceLocation& location, const PlyElement& element, uint64_t record) const {
    if (index < 0 || uint64_t(index) >= vertex_count_) OutOfRange(index, location, element, record);
  }
  [[noreturn]] void OutOfRange(int64_t index, const SourceLocation& location, const PlyElement& element,
                               uint64_t record) const;
  void Add(int64_t a, int64_t b, int64_t c) {
    mesh_->i0.push_back(uint32_t(a));
    mesh_->i1.push_back(uint32_t(b));
    mesh_->i2.push_back(uint32_t(c));
  }

  MeshSoA* mesh_;
  uint64_t vertex_count_;
};

/// Reads the body of a binary file (header.format tells the byte order) into `mesh`, whose
/// vertex arrays are already sized.
void ReadBinaryBody(std::string_view data, const PlyHeader& header, const MeshLayout& layout,
                    const std::string& path, MeshSoA* mesh);
/// The same for an ascii body.
void ReadAsciiBody(std::string_view data, const PlyHeader& header, const MeshLayout& layout,
                   const std::string& path, MeshSoA* mesh);

}  // namespace lanes::ply
