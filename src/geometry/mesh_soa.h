#pragma once
// A triangle mesh in structure-of-arrays form, in world space.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/bbox.h"
#include "core/huge_pages.h"
#include "core/vec.h"

namespace lanes {

/// A value per vertex or per triangle that a mesh file carries beside its geometry (Mitsuba 3's
/// mesh attributes, which its mesh_attribute texture reads), named as Mitsuba names them.
struct MeshAttribute {
  std::string name;       ///< "vertex_color", "vertex_<prefix>", "face_<prefix>", ...
  uint32_t channels = 1;  ///< values per element: 1 or 3 (4 for a colour with alpha)
  bool per_face = false;  ///< one entry per triangle (after triangulation), else per vertex
  std::vector<float> values;  ///< channels floats per element, in element order
};

/// Triangle mesh as separate coordinate and index arrays (the layout the builder and the
/// SIMD kernels read). normals/uvs are either empty or one entry per vertex. The arrays are
/// written once at load and read by every build and trace, hence huge pages.
struct MeshSoA {
  std::string name;  ///< the file it came from, for messages
  HugePageVector<float> px, py, pz;      ///< vertex positions
  HugePageVector<uint32_t> i0, i1, i2;   ///< triangle corners
  HugePageVector<float> nx, ny, nz;      ///< per-vertex shading normals (optional)
  HugePageVector<float> u, v;            ///< per-vertex texture coordinates (optional)
  /// Per triangle: its index among the source file's triangles after triangulation, before
  /// degenerate ones were dropped (what the ray/hit files call prim).
  HugePageVector<uint32_t> source_triangle;
  uint64_t dropped_degenerate = 0;    ///< zero-area triangles removed at load time
  /// Extra per-vertex and per-triangle values (only when the loader was asked for them); a
  /// per-face attribute follows the triangles through the zero-area drop, so entry t belongs
  /// to triangle t.
  std::vector<MeshAttribute> attributes;

  size_t VertexCount() const { return px.size(); }
  size_t TriangleCount() const { return i0.size(); }
  bool HasNormals() const { return !nx.empty(); }
  bool HasUvs() const { return !u.empty(); }
  Vec3 Position(uint32_t i) const { return {px[i], py[i], pz[i]}; }
  Vec3 Normal(uint32_t i) const { return {nx[i], ny[i], nz[i]}; }
  BBox Bounds() const;
  /// The attribute called `name`, or nullptr.
  const MeshAttribute* FindAttribute(std::string_view name) const;
};

}  // namespace lanes
