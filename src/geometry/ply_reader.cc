#include "geometry/ply_reader.h"

#include <limits>

#include "core/error.h"
#include "core/log.h"
#include "core/input_recorder.h"
#include "core/mapped_file.h"
#include "core/memory_budget.h"
#include "geometry/mesh_finish.h"
#include "geometry/ply_body.h"
#include "geometry/ply_header.h"

namespace lanes {
namespace ply {

std::string RecordName(const PlyElement& element, uint64_t record) {
  return "element '" + element.name + "' record " + std::to_string(record);
}

void TriangleAssembler::OutOfRange(int64_t index, const SourceLocation& location, const PlyElement& element,
                                   uint64_t record) const {
    throw Error(location, RecordName(element, record) + ": vertex index " + std::to_string(index) + " is out of range (the file has " +
                              std::to_string(vertex_count_) + " vertices)");
}

void TriangleAssembler::Face(const int64_t* corners, uint64_t n, const SourceLocation& location,
                             const PlyElement& element, uint64_t record) {
  if (n < 3)
    throw Error(location, RecordName(element, record) + ": a face needs at least 3 corners, this one has " + std::to_string(n));
  for (uint64_t k = 0; k < n; ++k) Check(corners[k], location, element, record);
  for (uint64_t k = 1; k + 1 < n; ++k) Add(corners[0], corners[k], corners[k + 1]);
}

void TriangleAssembler::Strip(const int64_t* corners, uint64_t n, const SourceLocation& location,
                              const PlyElement& element, uint64_t record) {
  uint64_t run = 0;  // corners since the last restart
  for (uint64_t k = 0; k < n; ++k) {
    if (corners[k] == -1) {
      run = 0;
      continue;
    }
    Check(corners[k], location, element, record);
    if (++run < 3) continue;
    const int64_t a = corners[k - 2], b = corners[k - 1], c = corners[k];
    if ((run - 3) % 2 == 0) Add(a, b, c);
    else Add(b, a, c);
  }
}

}  // namespace ply

namespace {

/// The attribute part of the layout: every vertex property that is not geometry (Mitsuba's
/// reserved names, and the uv pair lanes chose), every face property beside the index list.
void FindMeshAttributes(const std::string& path, std::vector<MeshAttribute>* attributes, ply::MeshLayout* layout) {
  const PlyElement& vertex = *layout->vertex;
  std::vector<bool> reserved(vertex.properties.size(), false);
  for (const char* name : {"x", "y", "z", "nx", "ny", "nz", "u", "v"})
    if (const int i = vertex.Find(name); i >= 0) reserved[size_t(i)] = true;
  if (layout->u >= 0) reserved[size_t(layout->u)] = reserved[size_t(layout->v)] = true;
  ply::FindAttributes(vertex, false, reserved, path, attributes, &layout->vertex_attributes);
  if (!layout->face) return;
  std::vector<MeshAttribute> face;
  std::vector<ply::AttributeSource> sources;
  ply::FindAttributes(*layout->face, true, {}, path, &face, &sources);
  if (face.empty()) return;
  if (layout->strips) {  // strip triangles would have no value (Mitsuba reads no strips at all)
    Warn(path + ": face attributes are not read from a file that also has triangle strips");
    return;
  }
  for (ply::AttributeSource& s : sources) s.attribute += uint32_t(attributes->size());
  attributes->insert(attributes->end(), face.begin(), face.end());
  layout->face_attributes = std::move(sources);
}

// Meshes beyond this are refused up front rather than failing in an allocation later.
constexpr uint64_t kMaxPlyBytes = uint64_t(16) << 30;

/// Finds the properties the mesh is made of. Throws Error at the header line of the
/// element that lacks them.
ply::MeshLayout FindLayout(const PlyHeader& header, const std::string& path, bool read_attributes,
                           std::vector<MeshAttribute>* attributes) {
  ply::MeshLayout layout;
  layout.vertex = header.Find("vertex");
  if (!layout.vertex) throw Error(SourceLocation{path}, "PLY file has no 'vertex' element");
  const PlyElement& vertex = *layout.vertex;
  const SourceLocation where{path, vertex.line};
  auto scalar = [&](const char* name, bool required) {
    const int i = vertex.Find(name);
    if (i < 0 && required) throw Error(where, std::string("element 'vertex' has no property '") + name + "'");
    if (i >= 0 && vertex.properties[size_t(i)].is_list)
      throw Error(where, std::string("vertex property '") + name + "' must be a scalar, not a list");
    return i;
  };
  layout.x = scalar("x", true);
  layout.y = scalar("y", true);
  layout.z = scalar("z", true);
  const int nx = scalar("nx", false), ny = scalar("ny", false), nz = scalar("nz", false);
  if (nx >= 0 && ny >= 0 && nz >= 0) { layout.nx = nx; layout.ny = ny; layout.nz = nz; }
  for (auto [u, v] : {std::pair{"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}}) {
    const int iu = scalar(u, false), iv = scalar(v, false);
    if (iu >= 0 && iv >= 0) { layout.u = iu; layout.v = iv; break; }
  }
  auto index_list = [&](const PlyElement& element, bool allow_vertex_index) {
    int i = element.Find("vertex_indices");
    if (i < 0 && allow_vertex_index) i = element.Find("vertex_index");
    const SourceLocation at{path, element.line};
    if (i < 0) throw Error(at, "element '" + element.name + "' has no list property 'vertex_indices'");
    const PlyProperty& p = element.properties[size_t(i)];
    if (!p.is_list || !PlyTypeIsInteger(p.type))
      throw Error(at, "property '" + p.name + "' of element '" + element.name + "' must be a list of integers");
    return i;
  };
  layout.face = header.Find("face");
  if (layout.face) layout.face_indices = index_list(*layout.face, true);
  layout.strips = header.Find("tristrips");
  if (layout.strips) layout.strip_indices = index_list(*layout.strips, false);
  if (!layout.face && !layout.strips) throw Error(SourceLocation{path}, "PLY file has no 'face' or 'tristrips' element");
  if (vertex.count > std::numeric_limits<uint32_t>::max())
    throw Error(where, "too many vertices for 32-bit indices (" + std::to_string(vertex.count) + ")");
  if (read_attributes) FindMeshAttributes(path, attributes, &layout);
  return layout;
}

}  // namespace

MeshSoA LoadPly(const std::string& path, const Transform& to_world, bool read_attributes) {
  const MappedFile file(path, kMaxPlyBytes, "mesh file");
  InputRecorder::RecordBytes(file.text());  // for the scene's input hash, when one is taken
  return LoadPlyBytes(file.text(), path, to_world, read_attributes);
}

MeshSoA LoadPlyBytes(std::string_view data, const std::string& path, const Transform& to_world,
                     bool read_attributes) {
  const PlyHeader header = ParsePlyHeader(data, path);
  std::vector<MeshAttribute> attributes;
  const ply::MeshLayout layout = FindLayout(header, path, read_attributes, &attributes);
  const std::string_view body = data.substr(header.body_offset);
  // Every record takes at least one byte (binary) or one character (ascii), so counts past
  // the body's size are wrong before anything is read or allocated.
  for (const PlyElement& e : header.elements) {
    const uint64_t least = header.format == PlyFormat::kAscii ? 1 : std::max<uint64_t>(1, e.RecordBytes());
    if (SaturatingMul(e.count, least) > body.size())
      throw Error(SourceLocation{path, e.line}, "element '" + e.name + "' claims " + std::to_string(e.count) +
                                                    " records, more than the file's " + std::to_string(body.size()) +
                                                    " body bytes can hold (truncated file, or a wrong count?)");
  }
  const uint64_t vertices = layout.vertex->count;
  const uint64_t faces = (layout.face ? layout.face->count : 0);
  uint64_t bytes = SaturatingMul(vertices, 12 + (layout.HasNormals() ? 12 : 0) + (layout.HasUvs() ? 8 : 0));
  bytes = SaturatingAdd(bytes, SaturatingMul(faces, 32));  // indices, source index, growth
  for (const MeshAttribute& a : attributes)
    bytes = SaturatingAdd(bytes, SaturatingMul(a.per_face ? faces : vertices, 4 * a.channels));
  CheckFitsInMemory(bytes, "loading this mesh (" + std::to_string(vertices) + " vertices, " +
                               std::to_string(faces) + " faces)", SourceLocation{path});

  MeshSoA mesh;
  mesh.name = path;
  for (auto* c : {&mesh.px, &mesh.py, &mesh.pz}) c->resize(vertices);
  if (layout.HasNormals())
    for (auto* c : {&mesh.nx, &mesh.ny, &mesh.nz}) c->resize(vertices);
  if (layout.HasUvs())
    for (auto* c : {&mesh.u, &mesh.v}) c->resize(vertices);
  for (auto* c : {&mesh.i0, &mesh.i1, &mesh.i2}) c->reserve(faces);
  for (MeshAttribute& a : attributes) {
    if (a.per_face) a.values.reserve(size_t(faces) * a.channels);
    else a.values.resize(size_t(vertices) * a.channels);
  }
  mesh.attributes = std::move(attributes);
  if (header.format == PlyFormat::kAscii) ply::ReadAsciiBody(body, header, layout, path, &mesh);
  else ply::ReadBinaryBody(body, header, layout, path, &mesh);
  if (mesh.i0.size() > std::numeric_limits<uint32_t>::max())
    throw Error(SourceLocation{path}, "mesh has too many triangles for 32-bit indices");
  FinishMesh(to_world, &mesh);
  return mesh;
}

}  // namespace lanes
