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
}

}  // namespace lanes::fuzz
