#include "render/assembly/mitsuba_scene_loader.h"

#include "core/error.h"
#include "core/log.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"
#include "render/assembly/scene_loader.h"
#include "render/integrators/integrator.h"
#include "render/integrators/moment_integrator.h"
#include "render/integrators/path_strategy.h"
#include "scene/scene_node.h"

namespace lanes {

void RejectUnread(const SceneNode& node) {
  const std::vector<std::string> unread = node.properties.UnreadNames();
  if (unread.empty()) return;
  const std::string& name = unread.front();
  throw Error(node.properties.LocationOf(name),
              "'" + name + "' is not a parameter lanes reads for <" + node.tag + " type=\"" + node.type +
                  "\"> (misspelt, or a Mitsuba feature lanes does not have)");
}

SceneNode NoriView(const SceneNode& node, const std::string& nori_type,
                   std::initializer_list<std::pair<const char*, const char*>> renames) {
  SceneNode view;
  view.tag = node.tag;
  view.type = nori_type;
  view.location = node.location;
  view.base_directory = node.base_directory;
  view.properties.set_object_location(node.location);
  view.properties.set_object_description(node.properties.object_description());
  view.properties.set_numbers_are_grey(node.properties.numbers_are_grey());
  for (const auto& [from, to] : renames) view.properties.CopyFrom(node.properties, from, to);
  return view;
}

namespace {

std::unique_ptr<Integrator> PathLike(const SceneNode& node, PathStrategy strategy) {
  const PropertyList& p = node.properties;
  // Mitsuba's depth counts path segments as lanes' does: 1 sees emitters, 2 adds direct light;
  // -1 (its default) is unbounded.
  strategy.max_depth = p.GetInteger("max_depth", -1);
  if (strategy.max_depth == 0 || strategy.max_depth < -1)
    throw Error(p.Has("max_depth") ? p.LocationOf("max_depth") : node.location,
                "'max_depth' must be -1 (unbounded) or at least 1");
  strategy.roulette_depth = p.GetInteger("rr_depth", 5);
  if (strategy.roulette_depth < 1)
    throw Error(p.LocationOf("rr_depth"), "'rr_depth' must be at least 1");
  strategy.hide_emitters = p.GetBoolean("hide_emitters", false);
  return MakePathIntegrator(strategy);
}

}  // namespace

namespace {

/// Mitsuba's aov integrator: `aovs` = "name:type, ..." passes, and the image of the nested
/// integrator (black without one, where Mitsuba writes no RGB at all).
void LoadAovIntegrator(const SceneNode& node, Scene* scene) {
  CheckChildren(node, {{"integrator", 1}});
  const PropertyList& p = node.properties;
  const std::string list = p.GetString("aovs");
  size_t start = 0;
  while (start <= list.size()) {
    size_t end = list.find(',', start);
    if (end == std::string::npos) end = list.size();
    std::string item = list.substr(start, end - start);
    item.erase(0, item.find_first_not_of(" \t\n"));
    item.erase(item.find_last_not_of(" \t\n") + 1);
    start = end + 1;
    if (item.empty()) continue;
    const size_t colon = item.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == item.size())
      throw Error(p.LocationOf("aovs"), "aov '" + item + "' is not name:type");
    const std::string name = item.substr(0, colon), type = item.substr(colon + 1);
    bool* wanted = nullptr;
    if (type == "albedo") {
      wanted = &scene->aovs.albedo;
      scene->aov_names.albedo = name;
    } else if (type == "sh_normal") {
      wanted = &scene->aovs.normal;
      scene->aov_names.normal = name;
    } else if (type == "depth") {
      wanted = &scene->aovs.depth;
      scene->aov_names.depth = name;
      scene->aov_names.depth_channel = "T";
    } else {
      throw Error(p.LocationOf("aovs"), "aov type '" + type + "' is not supported (lanes has albedo, sh_normal, depth)");
    }
    if (*wanted) throw Error(p.LocationOf("aovs"), "aov type '" + type + "' is asked for twice");
    *wanted = true;
  }
  if (!node.children.empty()) {
    LoadMitsubaIntegrator(*node.children[0], scene);
  } else {
    // Nothing to show in RGB: a path strategy that gathers no light at all.
    PathStrategy black;
    black.name = "aov";
    black.emitter_sampling = false;
    black.bsdf_continuation = false;
    black.max_depth = 1;
    black.hide_emitters = true;
    scene->integrator = MakePathIntegrator(black);
  }
  RejectUnread(node);
}

}  // namespace

void LoadMitsubaIntegrator(const SceneNode& node, Scene* scene) {
  if (node.type == "aov") {
    LoadAovIntegrator(node, scene);
    return;
  }
  if (node.type == "moment") {
    // The moments of one nested integrator's samples, its layers named after it.
    if (node.children.size() != 1 || node.children[0]->tag != "integrator")
      throw Error(node.location, "<integrator type=\"moment\"> needs exactly one nested <integrator>");
    const SceneNode& nested = *node.children[0];
    LoadMitsubaIntegrator(nested, scene);
    const std::string label = !nested.name.empty() ? nested.name : !nested.id.empty() ? nested.id : nested.type;
    scene->integrator = std::make_unique<MomentIntegrator>(std::move(scene->integrator), label);
    RejectUnread(node);
    return;
  }
  if (node.type == "ptracer") {
    // The Nori-dialect loader already reads the particle tracer with Mitsuba's names.
    CheckChildren(node, {});
    scene->integrator = MakeIntegrator(node.type, node.properties, node.location);
    RejectUnread(node);
    return;
  }
  CheckChildren(node, {});
  const PropertyList& p = node.properties;
  std::unique_ptr<Integrator> integrator;
  if (node.type == "path") {
    PathStrategy strategy;
    strategy.name = "path";
    integrator = PathLike(node, strategy);
  } else if (node.type == "direct") {
    // Mitsuba's direct: shading_samples sets both counts, each count its own parameter overrides.
    const int shading = p.GetInteger("shading_samples", 1);
    PathStrategy strategy;
    strategy.name = "direct";
    strategy.max_depth = 2;
    strategy.emitter_samples = p.GetInteger("emitter_samples", shading);
    strategy.bsdf_samples = p.GetInteger("bsdf_samples", shading);
    for (auto [name, count] : {std::pair{"emitter_samples", strategy.emitter_samples},
                               std::pair{"bsdf_samples", strategy.bsdf_samples}})
      if (count < 0 || count > 1024)
        throw Error(p.Has(name) ? p.LocationOf(name) : node.location,
                    std::string("'") + name + "' must be between 0 and 1024, got " + std::to_string(count));
    if (strategy.emitter_samples == 0) {
      strategy.emitter_sampling = false;
      strategy.emitter_samples = 1;
      strategy.emission = EmissionWeighting::kAlways;
    }
    if (strategy.bsdf_samples == 0) {
      strategy.bsdf_continuation = false;
      strategy.bsdf_samples = 1;
      if (strategy.emitter_sampling) strategy.emission = EmissionWeighting::kAfterDeltaOnly;
    }
    strategy.hide_emitters = p.GetBoolean("hide_emitters", false);
    integrator = MakePathIntegrator(strategy);
  } else {
    UnknownType(node, "path, direct, ptracer, aov or moment");
  }
  RejectUnread(node);
  scene->integrator = std::move(integrator);
}

Scene AssembleMitsubaScene(const SceneNode& root, const std::string& path) {
  if (root.tag != "scene") throw Error(root.location, "the root element must be <scene>");
  Scene scene;
  scene.path = path;
  const SceneNode *sensor = nullptr, *integrator = nullptr;
  for (const auto& child : root.children) {
    const SceneNode& c = *child;
    if (c.tag == "sensor") {
      if (sensor) throw Error(c.location, "a second <sensor>; lanes renders one (the first is at " +
                                              sensor->location.ToString() + ")");
      sensor = &c;
      LoadMitsubaSensor(c, &scene);
    } else if (c.tag == "integrator") {
      if (integrator) throw Error(c.location, "a second <integrator> (the first is at " +
                                                  integrator->location.ToString() + ")");
      integrator = &c;
      LoadMitsubaIntegrator(c, &scene);
    } else if (c.tag == "shape") {
      LoadMitsubaShape(c, &scene);
    } else if (c.tag == "emitter") {
      if (c.type == "area") throw Error(c.location, "an 'area' emitter must be inside the <shape> it makes emissive");
      scene.emitters.push_back(MitsubaEmitter(c));
    } else if (c.tag == "bsdf" || c.tag == "texture") {
      // Declarations for <ref>; what refers to them has its own copy.
      if (c.id.empty()) Warn(c.location.ToString() + ": <" + c.tag + "> without an id at the top level is unused");
    } else {
      throw Error(c.location, "<" + c.tag + "> is not supported at the top level of a scene by lanes");
    }
  }
  RejectUnread(root);
  if (!sensor) throw Error(root.location, "the scene has no <sensor>");
  if (!integrator) {
    // Mitsuba's default integrator.
    SceneNode path_node;
    path_node.tag = "integrator";
    path_node.type = "path";
    path_node.location = root.location;
    LoadMitsubaIntegrator(path_node, &scene);
  }
  IndexTriangles(root.location, &scene);
  return scene;
}

}  // namespace lanes
