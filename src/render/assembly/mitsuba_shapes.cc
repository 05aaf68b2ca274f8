// Mitsuba's <shape> plugins: meshes from files, its built-in flat shapes, and the BSDF and
// area emitter a shape carries.
#include <optional>

#include "core/error.h"
#include "geometry/mesh_edits.h"
#include "geometry/obj_loader.h"
#include "geometry/primitive_meshes.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"

namespace lanes {
namespace {

MeshSoA LoadShapeMesh(const SceneNode& node, const Transform& to_world) {
  const PropertyList& p = node.properties;
  if (node.type == "rectangle") return RectangleMesh(to_world);
  if (node.type == "cube") return CubeMesh(to_world);
  if (node.type != "obj") UnknownType(node, "obj, rectangle or cube");
  // The reader has resolved the file name against the scene's directory and <path>s.
  const std::string file = p.GetString("filename");
  MeshSoA mesh;
  try {
    if (node.type == "obj") {
      mesh = LoadObj(file, to_world);
      // Mitsuba flips OBJ's v by default to put v = 0 at an image's top row; lanes' textures put
      // v = 0 at the bottom row (texture.h), so its default is not to flip, and flip_tex_coords
      // = false is the one that flips.
      if (!p.GetBoolean("flip_tex_coords", true)) FlipTextureV(&mesh);
    } else {
      UnknownType(node, "obj, rectangle or cube");
    }
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + "\n  (shape declared at " + node.location.ToString() + ")");
  }
  return mesh;
}

}  // namespace

void LoadMitsubaShape(const SceneNode& node, Scene* scene) {
  CheckChildren(node, {{"bsdf", 1}, {"emitter", 1}});
  const PropertyList& p = node.properties;
  const Transform to_world = CheckedTransform(p, "to_world");
  Bsdf bsdf;  // Mitsuba's default: diffuse, reflectance 0.5 (as Nori's)
  std::optional<EmitterDesc> emitter;
  for (const auto& child : node.children) {
    if (child->tag == "bsdf") {
      bsdf = MitsubaBsdf(*child);
    } else {
      if (child->type != "area") UnknownType(*child, "area (the only emitter a shape can have)");
      emitter = MitsubaAreaEmitter(*child);
    }
  }
  MeshSoA mesh = LoadShapeMesh(node, to_world);
  if (p.GetBoolean("face_normals", false)) DropVertexNormals(&mesh);
  if (p.GetBoolean("flip_normals", false)) FlipNormals(&mesh);
  RejectUnread(node);
  scene->meshes.push_back(std::move(mesh));
  scene->bsdfs.push_back(std::move(bsdf));
  if (emitter) {
    emitter->mesh = uint32_t(scene->meshes.size() - 1);
    scene->emitters.push_back(std::move(*emitter));
  }
}

}  // namespace lanes
