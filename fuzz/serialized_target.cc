// FuzzSerialized: the .serialized path from bytes to traced answers.

#include <string_view>

#include "core/error.h"
#include "core/log.h"
#include "fuzz/fuzz_targets.h"
#include "fuzz/mesh_check.h"
#include "geometry/serialized_reader.h"

namespace lanes::fuzz {

void FuzzSerialized(std::span<const uint8_t> data) {
  SetWarningsEnabled(false);
  const std::string_view bytes(reinterpret_cast<const char*>(data.data()), data.size());
  // The first shape (read with or without the offset table) and the second (only through it).
  for (uint32_t shape = 0; shape < 2; ++shape) {
    MeshSoA mesh;
    try {
      mesh = LoadSerializedBytes(bytes, "fuzz.serialized", shape);
    } catch (const Error&) {
      continue;
    }
    CheckLoadedMesh(mesh);
  }
}

}  // namespace lanes::fuzz
