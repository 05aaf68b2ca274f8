// Mitsuba's <shape> plugins: meshes from files, its built-in flat shapes, and the BSDF and
// area emitter a shape carries.
#include "core/error.h"
#include "geometry/mesh_file.h"
#include "geometry/primitive_meshes.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"

namespace lanes {
namespace {

/// Mitsuba's mesh options for the shape. Texture coordinates: Mitsuba puts v = 0 at an image's
/// top row and lanes' textures at the bottom row (render/materials/texture.h), so lanes flips
/// exactly where Mitsuba does not (Mitsuba's obj flips by default, its ply and built-in shapes
/// do not).
MeshOptions ShapeMeshOptions(const SceneNode& node) {
  const PropertyList& p = node.properties;
  MeshOptions options;
  options.face_normals = p.GetBoolean("face_normals", false);
  // Mitsuba gives a mesh without normals smooth ones unless face_normals asks for flat shading.
  options.compute_missing_normals = !options.face_normals && node.type != "rectangle" && node.type != "cube";
  options.flip_normals = p.GetBoolean("flip_normals", false);
  const bool mitsuba_flips = (node.type == "obj" || node.type == "ply" || node.type == "serialized")
                                 ? p.GetBoolean("flip_tex_coords", node.type == "obj")
                                 : false;
  options.flip_tex_coords = !mitsuba_flips;
  options.read_attributes = node.type == "ply" && UsesMeshAttributes(node);
  return options;
}

MeshSoA LoadShapeMesh(const SceneNode& node, const Transform& to_world) {
  const PropertyList& p = node.properties;
  const MeshOptions options = ShapeMeshOptions(node);
  MeshSoA mesh;
  if (node.type == "rectangle" || node.type == "cube") {
    mesh = node.type == "rectangle" ? RectangleMesh(to_world) : CubeMesh(to_world);
    ApplyMeshOptions(options, &mesh);
    return mesh;
  }
  if (node.type != "obj" && node.type != "ply" && node.type != "serialized")
    UnknownType(node, "obj, ply, serialized, rectangle, cube, sphere, disk, cylinder, shapegroup or instance");
  // The reader has resolved the file name against the scene's directory and <path>s.
  const std::string file = p.GetString("filename");
  const int shape_index = node.type == "serialized" ? p.GetInteger("shape_index", 0) : 0;
  if (shape_index < 0) throw Error(p.LocationOf("shape_index"), "'shape_index' must be at least 0");
  try {
    mesh = node.type == "serialized" ? LoadSerialized(file, uint32_t(shape_index), to_world, options)
                                     : LoadMeshFile(file, to_world, options);
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + "\n  (shape declared at " + node.location.ToString() + ")");
  }
  return mesh;
}

}  // namespace

MitsubaShapeParts ReadMitsubaShape(const SceneNode& node) {
  CheckChildren(node, {{"bsdf", 1}, {"emitter", 1}});
  const PropertyList& p = node.properties;
  const Transform to_world = CheckedTransform(p, "to_world");
  MitsubaShapeParts parts;  // bsdf: Mitsuba's default, diffuse with reflectance 0.5 (as Nori's)
  const bool analytic = node.type == "sphere" || node.type == "disk" || node.type == "cylinder";
  if (analytic) {
    const bool flip = p.GetBoolean("flip_normals", false);
    if (node.type == "sphere") {
      parts.shape = AnalyticShape::Sphere(p.GetPoint("center", Vec3(0.0f)), p.GetFloat("radius", 1.0f), to_world,
                                          flip, node.location);
    } else if (node.type == "disk") {
      parts.shape = AnalyticShape::Disk(to_world, flip, node.location);
    } else {
      parts.shape = AnalyticShape::Cylinder(p.GetPoint("p0", Vec3(0.0f)), p.GetPoint("p1", Vec3(0, 0, 1)),
                                            p.GetFloat("radius", 1.0f), to_world, flip, node.location);
    }
  } else {
    parts.mesh = LoadShapeMesh(node, to_world);
  }
  {
    // The geometry first, so that mesh_attribute textures find this shape's attributes.
    MeshAttributeScope scope(parts.mesh ? &*parts.mesh : nullptr, node);
    for (const auto& child : node.children) {
      if (child->tag == "bsdf") {
        parts.bsdf = MitsubaBsdf(*child);
      } else {
        if (child->type != "area") UnknownType(*child, "area (the only emitter a shape can have)");
        parts.emitter = MitsubaAreaEmitter(*child);
      }
    }
  }
  RejectUnread(node);
  return parts;
}

void LoadMitsubaShape(const SceneNode& node, Scene* scene) {
  if (node.type == "shapegroup" || node.type == "instance") {
    LoadMitsubaInstancing(node, scene);
    return;
  }
  MitsubaShapeParts parts = ReadMitsubaShape(node);
  if (parts.shape) {
    const uint32_t k = AddAnalyticShape(scene, std::move(*parts.shape), std::move(parts.bsdf));
    if (parts.emitter) {
      parts.emitter->shape = int32_t(k);
      scene->emitters.push_back(std::move(*parts.emitter));
    }
    return;
  }
  const uint32_t m = AddMesh(scene, std::move(*parts.mesh), std::move(parts.bsdf));
  if (parts.emitter) {
    parts.emitter->mesh = m;
    scene->emitters.push_back(std::move(*parts.emitter));
  }
}

}  // namespace lanes
