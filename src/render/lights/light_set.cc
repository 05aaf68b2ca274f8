// LightSet: uniform selection over a small tagged variant of emitters. Each emitter type keeps
// its own math (area_light.cc, point_light.h, distant_disk_light.cc, env_map_light.cc,
// spot_light.cc, directional_light.h, mitsuba_env_map_light.cc); this
// file only picks one and folds the selection probability 1/N into densities and weights.

#include <cmath>
#include <type_traits>
#include <variant>

#include "geometry/mesh_soa.h"
#include "render/lights/area_light.h"
#include "render/lights/directional_light.h"
#include "render/lights/distant_disk_light.h"
#include "render/lights/emitter.h"
#include "render/lights/env_map_light.h"
#include "render/lights/mitsuba_env_map_light.h"
#include "render/lights/point_light.h"
#include "render/lights/spot_light.h"

namespace lanes {

using Light = std::variant<AreaLight, PointLight, DistantDiskLight, EnvMapLight, SpotLight, DirectionalLight,
                           MitsubaEnvMapLight>;
// Alternative indices, for switching on Light::index().
constexpr size_t kAreaLight = 0, kPointLight = 1, kDistantDisk = 2, kEnvMap = 3, kSpot = 4, kDirectional = 5,
                 kMitsubaEnvMap = 6;
static_assert(std::is_same_v<std::variant_alternative_t<kAreaLight, Light>, AreaLight> &&
              std::is_same_v<std::variant_alternative_t<kPointLight, Light>, PointLight> &&
              std::is_same_v<std::variant_alternative_t<kDistantDisk, Light>, DistantDiskLight> &&
              std::is_same_v<std::variant_alternative_t<kEnvMap, Light>, EnvMapLight> &&
              std::is_same_v<std::variant_alternative_t<kSpot, Light>, SpotLight> &&
              std::is_same_v<std::variant_alternative_t<kDirectional, Light>, DirectionalLight> &&
              std::is_same_v<std::variant_alternative_t<kMitsubaEnvMap, Light>, MitsubaEnvMapLight>);

namespace {

/// Radiance and density of an environment light (distantdisk or either envmap) toward d.
Vec3 EnvironmentRadiance(const Light& light, Vec3 d) {
  switch (light.index()) {
    case kDistantDisk: return std::get<kDistantDisk>(light).Radiance(d);
    case kEnvMap: return std::get<kEnvMap>(light).Radiance(d);
    default: return std::get<kMitsubaEnvMap>(light).Radiance(d);
  }
}
float EnvironmentPdf(const Light& light, Vec3 d) {
  switch (light.index()) {
    case kDistantDisk: return std::get<kDistantDisk>(light).Pdf(d);
    case kEnvMap: return std::get<kEnvMap>(light).Pdf(d);
    default: return std::get<kMitsubaEnvMap>(light).Pdf(d);
  }
}

}  // namespace

struct LightSet::Impl {
  std::vector<Light> lights;
  /// Per mesh: the index of its area light in `lights`, or -1.
  std::vector<int32_t> light_of_mesh;
  /// Indices of the distantdisk and envmap lights.
  std::vector<uint32_t> environment;
  SceneSphere sphere;

  const AreaLight* AreaOf(uint32_t mesh) const {
    if (mesh >= light_of_mesh.size() || light_of_mesh[mesh] < 0) return nullptr;
    return &std::get<AreaLight>(lights[light_of_mesh[mesh]]);
  }
  uint32_t Select(float u) const {
    const uint32_t n = uint32_t(lights.size());
    return std::min(uint32_t(std::fmax(u, 0.0f) * float(n)), n - 1);
  }
  float SelectionProbability() const { return 1.0f / float(lights.size()); }
};

LightSet::LightSet() : impl_(std::make_unique<Impl>()) {}
LightSet::~LightSet() = default;
LightSet::LightSet(LightSet&&) noexcept = default;
LightSet& LightSet::operator=(LightSet&&) noexcept = default;

LightSet LightSet::Build(std::vector<EmitterDesc> emitters, const std::vector<MeshSoA>& meshes,
                         const BBox& scene_bounds, std::span<const AnalyticShape> shapes) {
  LightSet set;
  Impl& impl = *set.impl_;
  impl.light_of_mesh.assign(meshes.size() + shapes.size(), -1);
  impl.lights.reserve(emitters.size());
  for (const EmitterDesc& desc : emitters) {
    const uint32_t index = uint32_t(impl.lights.size());
    switch (desc.type) {
      case EmitterType::kArea: {
        const bool on_shape = desc.shape >= 0;
        if (on_shape ? size_t(desc.shape) >= shapes.size() : desc.mesh >= meshes.size()) {
          throw Error(desc.location, "area emitter refers to " + std::string(on_shape ? "shape " : "mesh ") +
                                         std::to_string(on_shape ? uint32_t(desc.shape) : desc.mesh) + " of " +
                                         std::to_string(on_shape ? shapes.size() : meshes.size()));
        }
        const size_t object = on_shape ? meshes.size() + size_t(desc.shape) : desc.mesh;
        if (impl.light_of_mesh[object] >= 0) {
          throw Error(desc.location, (on_shape ? "shape " + std::to_string(desc.shape)
                                               : "mesh '" + meshes[desc.mesh].name + "'") +
                                         " already has an area emitter");
        }
        if (on_shape) {
          impl.lights.emplace_back(std::in_place_type<AreaLight>, desc, shapes[size_t(desc.shape)]);
        } else {
          impl.lights.emplace_back(std::in_place_type<AreaLight>, desc, meshes[desc.mesh]);
        }
        impl.light_of_mesh[object] = int32_t(index);
        break;
      }
      case EmitterType::kPoint:
        impl.lights.emplace_back(std::in_place_type<PointLight>, desc);
        break;
      case EmitterType::kDistantDisk:
        impl.lights.emplace_back(std::in_place_type<DistantDiskLight>, desc);
        impl.environment.push_back(index);
        break;
      case EmitterType::kEnvMap:
        impl.lights.emplace_back(std::in_place_type<EnvMapLight>, desc);
        impl.environment.push_back(index);
        break;
      case EmitterType::kMitsubaEnvMap:
        impl.lights.emplace_back(std::in_place_type<MitsubaEnvMapLight>, desc);
        impl.environment.push_back(index);
        break;
      case EmitterType::kSpot:
        impl.lights.emplace_back(std::in_place_type<SpotLight>, desc);
        break;
      case EmitterType::kDirectional:
        // A delta direction: no escaping ray sees it, so it is not in `environment`.
        impl.lights.emplace_back(std::in_place_type<DirectionalLight>, desc);
        break;
    }
  }
  if (!scene_bounds.Empty()) {
    impl.sphere.center = scene_bounds.Center();
    impl.sphere.radius = 0.5f * Length(scene_bounds.Extent());
  }
  // A point-sized or broken scene still needs a disk with area for environment photons.
  if (!(impl.sphere.radius > 0.0f) || !std::isfinite(impl.sphere.radius) || !IsFinite(impl.sphere.center)) {
    impl.sphere = SceneSphere();
  }
  return set;
}

size_t LightSet::size() const { return impl_->lights.size(); }

bool LightSet::HasEnvironment() const { return !impl_->environment.empty(); }

LightSample LightSet::Sample(Vec3 ref_p, float u_select, Vec2 u) const {
  if (empty()) return LightSample();
  const Light& light = impl_->lights[impl_->Select(u_select)];
  LightSample s;
  switch (light.index()) {
    case kAreaLight:
      s = std::get<kAreaLight>(light).Sample(ref_p, u);
      break;
    case kPointLight:
      s = std::get<kPointLight>(light).Sample(ref_p);
      break;
    case kDistantDisk:
      s = std::get<kDistantDisk>(light).Sample(u);
      break;
    case kEnvMap:
      s = std::get<kEnvMap>(light).Sample(u);
      break;
    case kSpot:
      s = std::get<kSpot>(light).Sample(ref_p);
      break;
    case kDirectional:
      s = std::get<kDirectional>(light).Sample();
      break;
    case kMitsubaEnvMap:
      s = std::get<kMitsubaEnvMap>(light).Sample(u);
      break;
  }
  const float n = float(impl_->lights.size());
  s.value *= n;
  s.pdf /= n;
  return s;
}

bool LightSet::IsEmissive(uint32_t mesh) const { return impl_->AreaOf(mesh) != nullptr; }

Vec3 LightSet::AreaRadiance(uint32_t mesh, Vec3 n, Vec3 to_viewer, const TexturePoint& at) const {
  const AreaLight* light = impl_->AreaOf(mesh);
  return light ? light->Radiance(n, to_viewer, at) : Vec3(0.0f);
}

float LightSet::AreaPdf(uint32_t mesh, Vec3 ref_p, Vec3 p_light, Vec3 n_light) const {
  const AreaLight* light = impl_->AreaOf(mesh);
  return light ? light->Pdf(ref_p, p_light, n_light) * impl_->SelectionProbability() : 0.0f;
}

Vec3 LightSet::Background(Vec3 d) const {
  Vec3 sum(0.0f);
  for (uint32_t i : impl_->environment) sum += EnvironmentRadiance(impl_->lights[i], d);
  return sum;
}

float LightSet::BackgroundPdf(Vec3 d) const {
  float sum = 0.0f;
  for (uint32_t i : impl_->environment) sum += EnvironmentPdf(impl_->lights[i], d);
  return empty() ? 0.0f : sum * impl_->SelectionProbability();
}

PhotonSample LightSet::SamplePhoton(float u_select, Vec2 u_position, Vec2 u_direction) const {
  if (empty()) return PhotonSample();
  const Light& light = impl_->lights[impl_->Select(u_select)];
  PhotonSample p;
  switch (light.index()) {
    case kAreaLight:
      p = std::get<kAreaLight>(light).SamplePhoton(u_position, u_direction);
      break;
    case kPointLight:
      p = std::get<kPointLight>(light).SamplePhoton(u_direction);
      break;
    case kDistantDisk:
      p = std::get<kDistantDisk>(light).SamplePhoton(u_position, u_direction, impl_->sphere);
      break;
    case kEnvMap:
      p = std::get<kEnvMap>(light).SamplePhoton(u_position, u_direction, impl_->sphere);
      break;
    case kSpot:
      p = std::get<kSpot>(light).SamplePhoton(u_direction);
      break;
    case kDirectional:
      p = std::get<kDirectional>(light).SamplePhoton(u_position, impl_->sphere);
      break;
    case kMitsubaEnvMap:
      p = std::get<kMitsubaEnvMap>(light).SamplePhoton(u_position, u_direction, impl_->sphere);
      break;
  }
  p.power *= float(impl_->lights.size());
  return p;
}

}  // namespace lanes
