// FuzzPly: the PLY path from bytes to traced answers.

#include <string_view>

#include "core/error.h"
#include "core/log.h"
#include "fuzz/fuzz_targets.h"
#include "fuzz/mesh_check.h"
#include "geometry/ply_reader.h"

namespace lanes::fuzz {

void FuzzPly(std::span<const uint8_t> data) {
  SetWarningsEnabled(false);
  const std::string_view bytes(reinterpret_cast<const char*>(data.data()), data.size());
  MeshSoA mesh;
  try {
    mesh = LoadPlyBytes(bytes, "fuzz.ply");
  } catch (const Error&) {
    return;
  }
  CheckLoadedMesh(mesh);
  // The same bytes with their attributes (which may fail where the plain load did not, on a
  // value it skips): the geometry must not change, and every attribute must fit the mesh.
  try {
    const MeshSoA with = LoadPlyBytes(bytes, "fuzz.ply", Transform(), true);
    LANES_CHECK(with.VertexCount() == mesh.VertexCount() && with.TriangleCount() == mesh.TriangleCount());
    for (const MeshAttribute& a : with.attributes)
      LANES_CHECK(a.values.size() == size_t(a.channels) * (a.per_face ? with.TriangleCount() : with.VertexCount()));
  } catch (const Error&) {
  }
}

}  // namespace lanes::fuzz
