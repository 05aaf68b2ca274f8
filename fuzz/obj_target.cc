// FuzzObj: the OBJ path from text to traced answers.

#include <string_view>

#include "core/error.h"
#include "core/log.h"
#include "fuzz/fuzz_targets.h"
#include "fuzz/mesh_check.h"
#include "geometry/obj_loader.h"

namespace lanes::fuzz {

void FuzzObj(std::span<const uint8_t> data) {
  SetWarningsEnabled(false);
  const std::string_view text(reinterpret_cast<const char*>(data.data()), data.size());
  MeshSoA mesh;
  try {
    mesh = LoadObjText(text, "fuzz.obj");
  } catch (const Error&) {
    return;
  }
  CheckLoadedMesh(mesh);
}

}  // namespace lanes::fuzz
