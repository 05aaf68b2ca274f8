// Mitsuba's <sensor> with its <film>, <rfilter> and <sampler>.
#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "core/memory_budget.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"
#include "render/assembly/scene_loader.h"
#include "render/camera/camera_desc.h"
#include "render/camera/film.h"
#include "render/samplers/sampler_desc.h"

namespace lanes {
namespace {

// Beyond this the filter's table is too coarse for its lobes, and the radius is likely a typo
// (the Nori loader's limit too).
constexpr float kMaxFilterRadius = 7.0f;

const SourceLocation& WhereIs(const PropertyList& p, const char* name) {
  return p.Has(name) ? p.LocationOf(name) : p.object_location();
}

ReconstructionFilter MitsubaFilter(const SceneNode& node) {
  CheckChildren(node, {});
  const PropertyList& p = node.properties;
  ReconstructionFilter filter = ReconstructionFilter::MitsubaGaussian();
  if (node.type == "gaussian") {
    filter = ReconstructionFilter::MitsubaGaussian(PositiveFloat(p, "stddev", 0.5f, kMaxFilterRadius / 4));
  } else if (node.type == "box") {
    filter = ReconstructionFilter::Box(PositiveFloat(p, "radius", 0.5f, kMaxFilterRadius));
  } else if (node.type == "tent") {
    filter = ReconstructionFilter::Tent(PositiveFloat(p, "radius", 1.0f, kMaxFilterRadius));
  } else if (node.type == "mitchell") {
    filter = ReconstructionFilter::Mitchell(2.0f, p.GetFloat("B", 1.0f / 3), p.GetFloat("C", 1.0f / 3));
  } else if (node.type == "lanczos") {
    const int lobes = p.GetInteger("lobes", 3);
    if (lobes < 1 || lobes > int(kMaxFilterRadius))
      throw Error(WhereIs(p, "lobes"), "lanczos 'lobes' must be between 1 and 7, got " + std::to_string(lobes));
    filter = ReconstructionFilter::Lanczos(lobes);
  } else {
    UnknownType(node, "gaussian, box, tent, mitchell or lanczos");
  }
  RejectUnread(node);
  return filter;
}

FilmDesc LoadFilm(const SceneNode& node, Scene* scene) {
  if (node.type != "hdrfilm") UnknownType(node, "hdrfilm");
  CheckChildren(node, {{"rfilter", 1}});
  const PropertyList& p = node.properties;
  FilmDesc film;
  film.width = p.GetInteger("width", film.width);
  film.height = p.GetInteger("height", film.height);
  for (auto [name, v] : {std::pair{"width", film.width}, std::pair{"height", film.height}})
    if (v < 1 || v > kMaxImageSide)
      throw Error(WhereIs(p, name), std::string("film '") + name + "' must be between 1 and " +
                                        std::to_string(kMaxImageSide) + ", got " + std::to_string(v));
  if (uint64_t(film.width) * uint64_t(film.height) > kMaxImagePixels)
    throw Error(node.location, "image of " + std::to_string(film.width) + "x" + std::to_string(film.height) +
                                   " pixels is too large");
  CheckFitsInMemory(RenderImageBytes(film.width, film.height),
                    "an image of " + std::to_string(film.width) + "x" + std::to_string(film.height) + " pixels",
                    node.location);
  const std::string format = p.GetString("pixel_format", "rgb");
  if (format == "rgba") {
    film.pixel_format = PixelFormat::kRgba;
  } else if (format != "rgb") {
    throw Error(p.LocationOf("pixel_format"), "pixel_format '" + format + "' is not supported (rgb or rgba)");
  }
  // lanes writes float EXR and a PNG beside it whatever these say.
  p.GetString("file_format", "openexr");
  p.GetString("component_format", "float16");
  p.GetBoolean("sample_border", false);
  film.crop_offset_x = p.GetInteger("crop_offset_x", 0);
  film.crop_offset_y = p.GetInteger("crop_offset_y", 0);
  film.crop_width = p.GetInteger("crop_width", 0);
  film.crop_height = p.GetInteger("crop_height", 0);
  try {
    film.CropWindow(film.width, film.height);
  } catch (const Error& e) {
    throw Error(node.location, std::string("film crop window: ") + e.what());
  }
  scene->filter = ReconstructionFilter::MitsubaGaussian();
  for (const auto& child : node.children) scene->filter = MitsubaFilter(*child);
  RejectUnread(node);
  return film;
}

void LoadSampler(const SceneNode& node, Scene* scene) {
  CheckChildren(node, {});
  const PropertyList& p = node.properties;
  const std::optional<SamplerKind> kind = ParseSamplerKind(node.type);
  if (!kind) UnknownType(node, SamplerKindNames());
  SamplerDesc desc;
  desc.kind = *kind;
  desc.sample_count = p.GetInteger("sample_count", 4);
  if (desc.sample_count < 1 || desc.sample_count > kMaxSampleCount)
    throw Error(WhereIs(p, "sample_count"), "sampler 'sample_count' must be between 1 and " +
                                                std::to_string(kMaxSampleCount) + ", got " +
                                                std::to_string(desc.sample_count));
  const int seed = p.GetInteger("seed", 0);
  if (seed < 0) throw Error(p.LocationOf("seed"), "sampler 'seed' must be at least 0");
  desc.seed = uint64_t(seed);  // added to --seed
  if (desc.kind == SamplerKind::kStratified || desc.kind == SamplerKind::kMultijitter ||
      desc.kind == SamplerKind::kOrthogonal)
    desc.jitter = p.GetBoolean("jitter", true);
  if (desc.kind == SamplerKind::kOrthogonal) {
    desc.strength = p.GetInteger("strength", 2);
    if (desc.strength < 2 || desc.strength > 8)
      throw Error(p.LocationOf("strength"), "orthogonal 'strength' must be between 2 and 8");
  }
  scene->sampler = desc;
  RejectUnread(node);
}

FovAxis ReadFovAxis(const PropertyList& p) {
  const std::string axis = p.GetString("fov_axis", "x");
  if (axis == "x") return FovAxis::kX;
  if (axis == "y") return FovAxis::kY;
  if (axis == "diagonal") return FovAxis::kDiagonal;
  if (axis == "smaller") return FovAxis::kSmaller;
  if (axis == "larger") return FovAxis::kLarger;
  throw Error(p.LocationOf("fov_axis"), "'fov_axis' must be x, y, diagonal, smaller or larger, got '" + axis + "'");
}

}  // namespace

void LoadMitsubaSensor(const SceneNode& node, Scene* scene) {
  CameraDesc desc;
  if (node.type == "perspective") {
    desc.kind = CameraKind::kPerspective;
  } else if (node.type == "thinlens") {
    desc.kind = CameraKind::kThinLens;
  } else if (node.type == "orthographic") {
    desc.kind = CameraKind::kOrthographic;
  } else {
    UnknownType(node, "perspective, thinlens or orthographic");
  }
  CheckChildren(node, {{"film", 1}, {"sampler", 1}});
  const PropertyList& p = node.properties;
  FilmDesc film;
  scene->filter = ReconstructionFilter::MitsubaGaussian();
  scene->sampler = SamplerDesc{};
  scene->sampler.sample_count = 4;  // Mitsuba's default sampler: independent, 4 samples
  for (const auto& child : node.children) {
    if (child->tag == "film") film = LoadFilm(*child, scene);
    if (child->tag == "sampler") LoadSampler(*child, scene);
  }
  desc.width = film.width;
  desc.height = film.height;
  if (desc.kind != CameraKind::kOrthographic) {
    if (p.Has("fov")) desc.fov = p.GetFloat("fov");
    desc.fov_axis = ReadFovAxis(p);
    if (p.Has("focal_length")) {
      if (p.Has("fov")) throw Error(p.LocationOf("focal_length"), "give fov or focal_length, not both");
      const std::string focal = p.GetString("focal_length");
      char* end = nullptr;
      const double mm = std::strtod(focal.c_str(), &end);
      if (!(mm > 0) || (std::string(end) != "mm" && *end != '\0'))
        throw Error(p.LocationOf("focal_length"), "'focal_length' must be a positive length in mm, e.g. 50mm");
      desc.focal_length_mm = float(mm);
    }
  }
  desc.near_clip = p.GetFloat("near_clip", desc.near_clip);
  desc.far_clip = p.GetFloat("far_clip", desc.far_clip);
  if (desc.kind == CameraKind::kPerspective) {
    desc.principal_point_offset_x = p.GetFloat("principal_point_offset_x", 0);
    desc.principal_point_offset_y = p.GetFloat("principal_point_offset_y", 0);
  }
  if (desc.kind == CameraKind::kThinLens) {
    desc.aperture_radius = p.GetFloat("aperture_radius", 1.0f);
    if (p.Has("focus_distance")) desc.focus_distance = p.GetFloat("focus_distance");
  }
  desc.to_world = CheckedTransform(p, "to_world");
  try {
    scene->camera = Camera::FromDesc(desc);
  } catch (const Error& e) {
    throw Error(node.location, e.what());
  }
  scene->film = film;
  RejectUnread(node);
}

}  // namespace lanes
