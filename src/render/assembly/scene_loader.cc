#include "render/assembly/scene_loader.h"

#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_scene_loader.h"

#include <cmath>
#include <filesystem>
#include <optional>

#include "core/input_recorder.h"
#include "core/log.h"
#include "core/memory_budget.h"
#include "geometry/obj_loader.h"
#include "geometry/ply_reader.h"
#include "render/materials/bsdf.h"
#include "render/lights/emitter.h"
#include "render/camera/film.h"
#include "render/integrators/integrator.h"
#include "scene/scene_node.h"
#include "scene/xml_reader.h"

namespace lanes {
namespace {

ReconstructionFilter MakeFilter(const SceneNode& node) {
  CheckChildren(node, {});
  const PropertyList& p = node.properties;
  if (node.type == "gaussian")
    return ReconstructionFilter::Gaussian(PositiveFloat(p, "radius", 2.0f, 7.0f), PositiveFloat(p, "stddev", 0.5f, 1e3f));
  // lanes' extensions to Nori: box and tent radii, and Mitsuba's lanczos.
  if (node.type == "box") return ReconstructionFilter::Box(PositiveFloat(p, "radius", 0.5f, 7.0f));
  if (node.type == "tent") return ReconstructionFilter::Tent(PositiveFloat(p, "radius", 1.0f, 7.0f));
  if (node.type == "mitchell")
    return ReconstructionFilter::Mitchell(PositiveFloat(p, "radius", 2.0f, 7.0f), p.GetFloat("B", 1.0f / 3),
                                          p.GetFloat("C", 1.0f / 3));
  if (node.type == "lanczos") {
    const int lobes = p.GetInteger("lobes", 3);
    if (lobes < 1 || lobes > 7)
      throw Error(p.Has("lobes") ? p.LocationOf("lobes") : node.location,
                  "'lobes' must be between 1 and 7, got " + std::to_string(lobes));
    return ReconstructionFilter::Lanczos(lobes);
  }
  UnknownType(node, "gaussian, box, tent, mitchell or lanczos");
}

void LoadCamera(const SceneNode& node, Scene* scene) {
  if (node.type != "perspective") UnknownType(node, "perspective");
  CheckChildren(node, {{"rfilter", 1}});
  const PropertyList& p = node.properties;
  const int width = p.GetInteger("width", 1280), height = p.GetInteger("height", 720);
  for (auto [name, v] : {std::pair{"width", width}, std::pair{"height", height}})
    if (v < 1 || v > kMaxImageSide)
      throw Error(p.Has(name) ? p.LocationOf(name) : node.location,
                  std::string("camera '") + name + "' must be between 1 and " + std::to_string(kMaxImageSide) +
                      ", got " + std::to_string(v));
  if (uint64_t(width) * uint64_t(height) > kMaxImagePixels)
    throw Error(node.location, "image of " + std::to_string(width) + "x" + std::to_string(height) +
                                   " pixels is too large (at most " + std::to_string(kMaxImagePixels) + " pixels)");
  CheckFitsInMemory(RenderImageBytes(width, height),
                    "an image of " + std::to_string(width) + "x" + std::to_string(height) + " pixels", node.location);
  const float fov = p.GetFloat("fov", 30.0f);
  if (!(fov > 0 && fov < 180))
    throw Error(p.Has("fov") ? p.LocationOf("fov") : node.location, "camera 'fov' must be in (0, 180) degrees");
  const float near_clip = p.GetFloat("nearClip", 1e-4f), far_clip = p.GetFloat("farClip", 1e4f);
  if (!(near_clip > 0) || !(far_clip > near_clip))
    throw Error(node.location, "camera needs 0 < nearClip < farClip");
  const Transform to_world = CheckedTransform(p, "toWorld");
  scene->camera = Camera(PerspectiveCamera(width, height, fov, near_clip, far_clip, to_world));
  scene->film.width = width;
  scene->film.height = height;
  for (const auto& child : node.children) {
    scene->filter = MakeFilter(*child);
    WarnUnread(*child);
  }
}

/// Scene-level emitters are the ones that need no mesh.
void LoadSceneEmitter(const SceneNode& node, Scene* scene) {
  CheckChildren(node, {});
  if (node.type == "area")
    throw Error(node.location, "an 'area' emitter must be inside the <mesh> it makes emissive");
  scene->emitters.push_back(LoadEmitter(node));
}

void LoadMesh(const SceneNode& node, const std::string& base_directory, Scene* scene) {
  if (node.type != "obj" && node.type != "ply") UnknownType(node, "obj or ply");
  CheckChildren(node, {{"bsdf", 1}, {"emitter", 1}});
  const PropertyList& p = node.properties;
  std::filesystem::path file = p.GetString("filename");
  if (file.is_relative()) file = std::filesystem::path(base_directory) / file;
  const Transform to_world = CheckedTransform(p, "toWorld");
  Bsdf bsdf;  // Nori's default: diffuse, albedo 0.5
  std::optional<EmitterDesc> emitter;
  for (const auto& child : node.children) {
    if (child->tag == "bsdf") {
      bsdf = LoadBsdf(*child);
    } else {
      if (child->type != "area") UnknownType(*child, "area (the only emitter a mesh can have)");
      CheckChildren(*child, {});
      emitter = LoadEmitter(*child);
    }
    WarnUnread(*child);
  }
  try {
    const std::string path = file.lexically_normal().string();
    scene->meshes.push_back(node.type == "ply" ? LoadPly(path, to_world) : LoadObj(path, to_world));
  } catch (const Error& e) {
    // Say which scene line asked for the mesh, too.
    throw Error(std::string(e.what()) + "\n  (mesh requested at " + node.location.ToString() + ")");
  }
  scene->bsdfs.push_back(std::move(bsdf));
  if (emitter) {
    emitter->mesh = uint32_t(scene->meshes.size() - 1);
    scene->emitters.push_back(std::move(*emitter));
  }
}

}  // namespace

Scene AssembleScene(const SceneNode& root, const std::string& path) {
  if (root.dialect == SceneDialect::kMitsuba3) return AssembleMitsubaScene(root, path);
  if (root.tag == "test")
    throw Error(root.location, "<test> scenes (ttest, chi2test) are not supported in this version of lanes");
  if (root.tag != "scene") throw Error(root.location, "the root element must be <scene>, not <" + root.tag + ">");
  CheckChildren(root, {{"camera", 1}, {"integrator", 1}, {"sampler", 1}, {"mesh", 1 << 30}, {"emitter", 1 << 30}});

  Scene scene;
  scene.path = path;
  const SceneNode *camera = nullptr, *integrator = nullptr;
  for (const auto& child : root.children) {
    const SceneNode& c = *child;
    if (c.tag == "camera") {
      camera = &c;
      LoadCamera(c, &scene);
    } else if (c.tag == "integrator") {
      integrator = &c;
      CheckChildren(c, {});
      scene.integrator = MakeIntegrator(c.type, c.properties, c.location);
    } else if (c.tag == "sampler") {
      const std::optional<SamplerKind> kind = ParseSamplerKind(c.type);
      if (!kind) UnknownType(c, SamplerKindNames());
      CheckChildren(c, {});
      const int spp = c.properties.GetInteger("sampleCount", 1);
      if (spp < 1 || spp > kMaxSampleCount)
        throw Error(c.properties.Has("sampleCount") ? c.properties.LocationOf("sampleCount") : c.location,
                    "sampler 'sampleCount' must be between 1 and " + std::to_string(kMaxSampleCount) +
                        ", got " + std::to_string(spp));
      scene.sampler.kind = *kind;
      scene.sampler.sample_count = spp;
    } else if (c.tag == "mesh") {
      LoadMesh(c, root.base_directory, &scene);
    } else if (c.tag == "emitter") {
      LoadSceneEmitter(c, &scene);
    }
    WarnUnread(c);
  }
  WarnUnread(root);
  if (!camera) throw Error(root.location, "the scene has no <camera>");
  if (!integrator) throw Error(root.location, "the scene has no <integrator>");

  IndexTriangles(root.location, &scene);
  return scene;
}

Scene LoadScene(const std::string& path, const SceneDefines& defines) {
  InputRecorder inputs;
  std::unique_ptr<SceneNode> root = ReadSceneFile(path, defines);
  Scene scene = AssembleScene(*root, path);
  scene.input_hash = inputs.Hash();
  return scene;
}

}  // namespace lanes
