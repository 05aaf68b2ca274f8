#include "geometry/mesh_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/error.h"
#include "geometry/obj_loader.h"
#include "geometry/ply_reader.h"
#include "geometry/serialized_reader.h"

namespace lanes {
namespace {

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

}  // namespace

bool IsMeshFileName(const std::string& path) {
  const std::string ext = LowerExtension(path);
  return ext == ".obj" || ext == ".ply" || ext == ".serialized";
}

MeshSoA LoadMeshFile(const std::string& path, const Transform& to_world, const MeshOptions& options) {
  const std::string ext = LowerExtension(path);
  MeshSoA mesh;
  if (ext == ".obj") mesh = LoadObj(path, to_world);
  else if (ext == ".ply") mesh = LoadPly(path, to_world, options.read_attributes);
  else if (ext == ".serialized") mesh = LoadSerialized(path, 0, to_world);
  else
    throw Error(SourceLocation{path}, "unknown mesh file type '" + ext +
                                          "' (lanes reads .obj, .ply and .serialized meshes)");
  ApplyMeshOptions(options, &mesh);
  return mesh;
}

MeshSoA LoadSerialized(const std::string& path, uint32_t shape_index, const Transform& to_world,
                       const MeshOptions& options) {
  MeshSoA mesh = LoadSerialized(path, shape_index, to_world);
  ApplyMeshOptions(options, &mesh);
  return mesh;
}

}  // namespace lanes
