#include "geometry/obj_loader.h"

#include <tiny_obj_loader.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <cmath>
#include <istream>
#include <streambuf>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "core/error.h"
#include "core/huge_pages.h"
#include "core/input_recorder.h"
#include "core/mapped_file.h"
#include "core/memory_budget.h"
#include "core/log.h"
#include "geometry/mesh_finish.h"
#include "geometry/obj_validation.h"

namespace lanes {
namespace {

// Meshes beyond this are refused up front rather than failing in an allocation later.
constexpr uint64_t kMaxObjBytes = uint64_t(8) << 30;

/// A read-only istream over memory, so tinyobjloader parses the mapped file without a copy.
class MemoryStreamBuffer : public std::streambuf {
 public:
  explicit MemoryStreamBuffer(std::string_view text) {
    char* p = const_cast<char*>(text.data());  // get area only: never written through
    setg(p, p, p + text.size());
  }
};

/// "… (line 7.)" in tinyobjloader's messages, if present.
int LineFromMessage(const std::string& message) {
  size_t at = message.find("line ");
  if (at == std::string::npos) return 0;
  return std::atoi(message.c_str() + at + 5);
}

struct CornerKey {
  int v, t, n;
  bool operator==(const CornerKey& o) const { return v == o.v && t == o.t && n == o.n; }
};
struct CornerKeyHash {
  size_t operator()(const CornerKey& k) const {
    return size_t(k.v) * 73856093u ^ size_t(k.t) * 19349663u ^ size_t(k.n) * 83492791u;
  }
};



/// Upper bound on the bytes LoadObjText allocates for a file with these records, from
/// the containers it fills: tinyobjloader's attributes (positions with their optional colour)
/// and their concatenated copy, its per-corner index_t and per-face arrays, our corner map,
/// the (position, uv, normal) vertex map when the file has normals or uvs, and the mesh.
uint64_t ObjLoadBytes(const ObjTextSummary& s) {
  const uint64_t triangles = s.corners > 2 * s.faces ? s.corners - 2 * s.faces : 0;
  const bool may_remap = s.normals > 0 || s.texcoords > 0;
  uint64_t bytes = SaturatingMul(s.positions, 36);
  bytes = SaturatingAdd(bytes, SaturatingMul(s.normals, 24));
  bytes = SaturatingAdd(bytes, SaturatingMul(s.texcoords, 16));
  bytes = SaturatingAdd(bytes, SaturatingMul(s.faces, 12));
  bytes = SaturatingAdd(bytes, SaturatingMul(s.corners, 16));
  bytes = SaturatingAdd(bytes, SaturatingMul(triangles, 16));
  // Remapping makes up to one vertex per corner: its source ids, hash-map node, attributes.
  bytes = SaturatingAdd(bytes, may_remap ? SaturatingMul(s.corners, 92) : SaturatingMul(s.positions, 12));
  return bytes;
}

/// tinyobjloader's output for a whole file, possibly parsed in pieces.
struct ObjPiece {
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::string warning;
  bool out_of_bounds = false;
};

struct ParsedObj {
  std::vector<std::unique_ptr<ObjPiece>> pieces;             // own the shapes
  std::vector<const tinyobj::shape_t*> shapes;                // in file order
  HugePageVector<float> vertices, normals, texcoords;         // concatenated over pieces
};

/// Files above this are parsed in pieces in parallel (when they use absolute indices only).
constexpr size_t kPieceBytes = size_t(4) << 20;

ParsedObj ParseWithTinyObj(std::string_view text, const std::string& path, bool relative_indices) {
  // Absolute face indices survive parsing a piece alone (tinyobjloader keeps an index past the
  // piece's own vertices as it is), so pieces concatenate into the same mesh as one parse.
  const size_t pieces = relative_indices ? 1 : std::max<size_t>(1, text.size() / kPieceBytes);
  const std::vector<size_t> starts = SplitAtLines(text, pieces);
  const size_t count = starts.size() - 1;
  ParsedObj out;
  out.pieces.resize(count);
  std::vector<std::string> errors(count);
  tbb::parallel_for(size_t(0), count, [&](size_t i) {
    auto piece = std::make_unique<ObjPiece>();
    MemoryStreamBuffer buffer(text.substr(starts[i], starts[i + 1] - starts[i]));
    std::istream stream(&buffer);
    std::vector<tinyobj::material_t> materials;  // lanes does not use materials
    std::string warning;
    // No material reader: mtllib lines are ignored. triangulate = false: we fan-triangulate,
    // as Nori does. No vertex colours.
    const bool ok = tinyobj::LoadObj(&piece->attrib, &piece->shapes, &materials, &warning, &errors[i], &stream,
                                     nullptr, /*triangulate=*/false, /*default_vcols_fallback=*/false);
    if (ok) errors[i].clear();  // only a failed parse is an error
    else if (errors[i].empty()) errors[i] = "unknown parse failure";
    piece->out_of_bounds = warning.find("out of bounds") != std::string::npos;
    piece->warning = std::move(warning);
    out.pieces[i] = std::move(piece);
  });
  for (size_t i = 0; i < count; ++i) {
    if (errors[i].empty()) continue;
    std::string message = errors[i];
    while (!message.empty() && (message.back() == '\n' || message.back() == '.')) message.pop_back();
    int line = LineFromMessage(message);
    if (line > 0) line += int(std::count(text.begin(), text.begin() + long(starts[i]), '\n'));
    const size_t paren = message.find(" (line");
    if (paren != std::string::npos) message = message.substr(0, paren);
    throw Error(SourceLocation{path, line}, "malformed OBJ: " + message);
  }
  if (count == 1 && out.pieces[0]->out_of_bounds)
    throw Error(SourceLocation{path, LineFromMessage(out.pieces[0]->warning)},
                "face refers to a vertex that does not exist");
  size_t vertex_floats = 0, normal_floats = 0, texcoord_floats = 0;
  for (const auto& piece : out.pieces) {
    vertex_floats += piece->attrib.vertices.size();
    normal_floats += piece->attrib.normals.size();
    texcoord_floats += piece->attrib.texcoords.size();
  }
  out.vertices.reserve(vertex_floats);
  out.normals.reserve(normal_floats);
  out.texcoords.reserve(texcoord_floats);
  for (const auto& piece : out.pieces) {
    const tinyobj::attrib_t& a = piece->attrib;
    out.vertices.insert(out.vertices.end(), a.vertices.begin(), a.vertices.end());
    out.normals.insert(out.normals.end(), a.normals.begin(), a.normals.end());
    out.texcoords.insert(out.texcoords.end(), a.texcoords.begin(), a.texcoords.end());
    for (const tinyobj::shape_t& shape : piece->shapes) out.shapes.push_back(&shape);
  }
  return out;
}

}  // namespace

MeshSoA LoadObj(const std::string& path, const Transform& to_world) {
  const MappedFile file(path, kMaxObjBytes, "mesh file");
  InputRecorder::RecordBytes(file.text());  // for the scene's input hash, when one is taken
  return LoadObjText(file.text(), path, to_world);
}

MeshSoA LoadObjText(std::string_view text, const std::string& path, const Transform& to_world) {
  const ObjTextSummary summary = ValidateObjText(text, path);
  CheckFitsInMemory(ObjLoadBytes(summary),
                    "loading this mesh (" + std::to_string(summary.positions) + " vertices, " +
                        std::to_string(summary.faces) + " faces)",
                    SourceLocation{path});
  const ParsedObj parsed = ParseWithTinyObj(text, path, summary.has_relative_indices);
  const HugePageVector<float>& vertices = parsed.vertices;
  const HugePageVector<float>& normals = parsed.normals;
  const HugePageVector<float>& texcoords = parsed.texcoords;
  const size_t position_count = vertices.size() / 3;
  const size_t normal_count = normals.size() / 3;
  const size_t uv_count = texcoords.size() / 2;

  // Use normals/uvs only if every corner has one; a partial set cannot be interpolated.
  bool all_normals = normal_count > 0, all_uvs = uv_count > 0;
  size_t corner_count = 0;
  uint64_t face = 0;
  for (const tinyobj::shape_t* shape : parsed.shapes) {
    size_t corner = 0;
    for (const auto fv : shape->mesh.num_face_vertices) {
      for (unsigned k = 0; k < fv; ++k) {
        const tinyobj::index_t& idx = shape->mesh.indices[corner + k];
        all_normals &= idx.normal_index >= 0;
        all_uvs &= idx.texcoord_index >= 0;
        if (idx.vertex_index < 0 || size_t(idx.vertex_index) >= position_count ||
            (idx.normal_index >= 0 && size_t(idx.normal_index) >= normal_count) ||
            (idx.texcoord_index >= 0 && size_t(idx.texcoord_index) >= uv_count))
          throw Error(SourceLocation{path, LineOfFace(text, face)},
                      "face refers to a vertex, normal or uv that does not exist");
      }
      corner += fv;
      ++face;
    }
    LANES_CHECK(corner == shape->mesh.indices.size());
    corner_count += corner;
  }
  if (normal_count > 0 && !all_normals)
    Warn(path + ": some faces have no normals; using geometric normals for the whole mesh");
  if (corner_count > std::numeric_limits<uint32_t>::max() / 2)
    throw Error(SourceLocation{path}, "mesh has too many face corners for 32-bit indices");

  MeshSoA mesh;
  mesh.name = path;

  // Map each face corner to a mesh vertex. Without normals or uvs the OBJ's positions are the
  // vertices; otherwise distinct (position, uv, normal) triples become vertices.
  const bool remap = all_normals || all_uvs;
  HugePageVector<uint32_t> corner_vertex(corner_count);
  std::vector<int> source_position, source_normal, source_uv;
  if (!remap) {
    size_t c = 0;
    for (const tinyobj::shape_t* shape : parsed.shapes)
      for (const tinyobj::index_t& idx : shape->mesh.indices) corner_vertex[c++] = uint32_t(idx.vertex_index);
    source_position.resize(position_count);
    for (size_t i = 0; i < position_count; ++i) source_position[i] = int(i);
  } else {
    std::unordered_map<CornerKey, uint32_t, CornerKeyHash> vertex_of;
    vertex_of.reserve(position_count);
    size_t c = 0;
    for (const tinyobj::shape_t* shape : parsed.shapes)
      for (const tinyobj::index_t& idx : shape->mesh.indices) {
        CornerKey key{idx.vertex_index, all_uvs ? idx.texcoord_index : -1,
                      all_normals ? idx.normal_index : -1};
        auto [it, inserted] = vertex_of.try_emplace(key, uint32_t(source_position.size()));
        if (inserted) {
          source_position.push_back(key.v);
          source_uv.push_back(key.t);
          source_normal.push_back(key.n);
        }
        corner_vertex[c++] = it->second;
      }
  }

  const size_t vertex_count = source_position.size();
  mesh.px.resize(vertex_count);
  mesh.py.resize(vertex_count);
  mesh.pz.resize(vertex_count);
  if (all_normals) { mesh.nx.resize(vertex_count); mesh.ny.resize(vertex_count); mesh.nz.resize(vertex_count); }
  if (all_uvs) { mesh.u.resize(vertex_count); mesh.v.resize(vertex_count); }
  std::atomic<bool> non_finite{false}, too_far{false}, zero_normal{false};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, vertex_count, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      const float* p = &vertices[3 * size_t(source_position[i])];
      Vec3 w = to_world.ApplyPoint({p[0], p[1], p[2]});
      if (!IsFinite(w)) non_finite = true;
      else if (std::max({std::fabs(w.x), std::fabs(w.y), std::fabs(w.z)}) > kMaxWorldCoordinate) too_far = true;
      mesh.px[i] = w.x; mesh.py[i] = w.y; mesh.pz[i] = w.z;
      if (all_normals) {
        const float* n = &normals[3 * size_t(source_normal[i])];
        Vec3 wn = to_world.ApplyNormal({n[0], n[1], n[2]});
        float len = Length(wn);
        if (!(len > 0) || !std::isfinite(len)) zero_normal = true; else wn = wn / len;
        mesh.nx[i] = wn.x; mesh.ny[i] = wn.y; mesh.nz[i] = wn.z;
      }
      if (all_uvs) {
        const float* t = &texcoords[2 * size_t(source_uv[i])];
        mesh.u[i] = t[0]; mesh.v[i] = t[1];
      }
    }
  });
  if (non_finite)
    throw Error(SourceLocation{path}, "vertex positions are not finite after applying toWorld");
  if (too_far)
    throw Error(SourceLocation{path}, "vertex coordinates exceed 1e12 in magnitude after applying toWorld; "
                                      "lanes' single-precision intersection tests lose every hit that far out "
                                      "(scale the scene down)");
  if (zero_normal) {
    Warn(path + ": some normals have zero length; using geometric normals for the whole mesh");
    mesh.nx.clear(); mesh.ny.clear(); mesh.nz.clear();
  }

  // Fan-triangulate in file order and drop zero-area triangles. The arrays are reserved for
  // the fans' triangle count, so each is allocated once.
  const size_t most_triangles = corner_count - 2 * std::min<size_t>(face, corner_count / 2);
  for (auto* indices : {&mesh.i0, &mesh.i1, &mesh.i2, &mesh.source_triangle}) indices->reserve(most_triangles);
  size_t c = 0;
  uint32_t source_index = 0;
  for (const tinyobj::shape_t* shape : parsed.shapes) {
    for (const auto fv : shape->mesh.num_face_vertices) {
      const uint32_t a = corner_vertex[c];
      for (unsigned k = 1; k + 1 < fv; ++k, ++source_index) {
        const uint32_t b = corner_vertex[c + k], d = corner_vertex[c + k + 1];
        if (IsZeroArea(mesh.Position(a), mesh.Position(b), mesh.Position(d))) {
          ++mesh.dropped_degenerate;
          continue;
        }
        mesh.i0.push_back(a);
        mesh.i1.push_back(b);
        mesh.i2.push_back(d);
        mesh.source_triangle.push_back(source_index);
      }
      c += fv;
    }
  }
  if (mesh.TriangleCount() == 0)
    throw Error(SourceLocation{path}, mesh.dropped_degenerate > 0
                                          ? "mesh has only zero-area triangles"
                                          : "mesh has no faces (is this an OBJ file?)");
  return mesh;
}

}  // namespace lanes
