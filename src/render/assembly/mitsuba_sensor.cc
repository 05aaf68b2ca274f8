// Mitsuba's <sensor> with its <film>, <rfilter> and <sampler>.
#include <cmath>

#include "core/error.h"
#include "core/memory_budget.h"
#include "core/vec.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"
#include "render/assembly/scene_loader.h"
#include "render/camera/film.h"

namespace lanes {
namespace {

constexpr double kPiDouble = 3.14159265358979323846;

const SourceLocation& WhereIs(const PropertyList& p, const char* name) {
  return p.Has(name) ? p.LocationOf(name) : p.object_location();
}

ReconstructionFilter MitsubaFilter(const SceneNode& node) {
  CheckChildren(node, {});
  const PropertyList& p = node.properties;
  ReconstructionFilter filter = ReconstructionFilter::Gaussian();
  auto only_default_radius = [&](float radius) {
    if (p.Has("radius") && p.GetFloat("radius") != radius)
      throw Error(p.LocationOf("radius"), "a " + node.type + " filter radius other than " + std::to_string(radius) +
                                              " is not supported yet");
  };
  if (node.type == "gaussian") {
    // Mitsuba's gaussian reaches 4 standard deviations.
    const float stddev = PositiveFloat(p, "stddev", 0.5f, 1e3f);
    filter = ReconstructionFilter::Gaussian(4 * stddev, stddev);
  } else if (node.type == "box") {
    only_default_radius(0.5f);
    filter = ReconstructionFilter::Box();
  } else if (node.type == "tent") {
    only_default_radius(1.0f);
    filter = ReconstructionFilter::Tent();
  } else if (node.type == "mitchell") {
    filter = ReconstructionFilter::Mitchell(2.0f, p.GetFloat("B", 1.0f / 3), p.GetFloat("C", 1.0f / 3));
  } else {
    UnknownType(node, "gaussian, box, tent or mitchell");
  }
  RejectUnread(node);
  return filter;
}

struct FilmSize {
  int width = 768, height = 576;  // Mitsuba's hdrfilm defaults
};

FilmSize LoadFilm(const SceneNode& node, Scene* scene) {
  if (node.type != "hdrfilm") UnknownType(node, "hdrfilm");
  CheckChildren(node, {{"rfilter", 1}});
  const PropertyList& p = node.properties;
  FilmSize size;
  size.width = p.GetInteger("width", size.width);
  size.height = p.GetInteger("height", size.height);
  for (auto [name, v] : {std::pair{"width", size.width}, std::pair{"height", size.height}})
    if (v < 1 || v > kMaxImageSide)
      throw Error(WhereIs(p, name), std::string("film '") + name + "' must be between 1 and " +
                                        std::to_string(kMaxImageSide) + ", got " + std::to_string(v));
  if (uint64_t(size.width) * uint64_t(size.height) > kMaxImagePixels)
    throw Error(node.location, "image of " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                                   " pixels is too large");
  CheckFitsInMemory(RenderImageBytes(size.width, size.height),
                    "an image of " + std::to_string(size.width) + "x" + std::to_string(size.height) + " pixels",
                    node.location);
  // lanes writes float EXR and a PNG beside it whatever these say; RGB is what both hold.
  const std::string format = p.GetString("pixel_format", "rgb");
  if (format != "rgb")
    throw Error(p.LocationOf("pixel_format"), "pixel_format '" + format + "' is not supported (lanes writes rgb)");
  p.GetString("file_format", "openexr");
  p.GetString("component_format", "float16");
  p.GetBoolean("sample_border", false);
  for (const char* crop : {"crop_offset_x", "crop_offset_y", "crop_width", "crop_height"})
    if (p.Has(crop)) throw Error(p.LocationOf(crop), "film crop windows are not supported yet");
  for (const auto& child : node.children) scene->filter = MitsubaFilter(*child);
  if (node.children.empty()) scene->filter = ReconstructionFilter::Gaussian(2.0f, 0.5f);
  RejectUnread(node);
  return size;
}

void LoadSampler(const SceneNode& node, Scene* scene) {
  CheckChildren(node, {});
  if (node.type != "independent") UnknownType(node, "independent");
  const PropertyList& p = node.properties;
  const int spp = p.GetInteger("sample_count", 4);
  if (spp < 1 || spp > kMaxSampleCount)
    throw Error(WhereIs(p, "sample_count"), "sampler 'sample_count' must be between 1 and " +
                                                std::to_string(kMaxSampleCount) + ", got " + std::to_string(spp));
  scene->sample_count = spp;
  if (p.Has("seed")) p.GetInteger("seed");  // lanes' --seed decides; per-pixel streams need no other
  RejectUnread(node);
}

/// The horizontal field of view, in degrees, that Mitsuba's fov along `axis` gives.
float HorizontalFov(const PropertyList& p, int width, int height) {
  double fov;
  if (p.Has("fov")) {
    fov = p.GetFloat("fov");
  } else {
    // Mitsuba's default lens: a 50 mm focal length on a 36 mm wide (35 mm format) film.
    const std::string focal = p.GetString("focal_length", "50mm");
    const double mm = std::atof(focal.c_str());
    if (!(mm > 0)) throw Error(p.LocationOf("focal_length"), "'focal_length' must be positive, e.g. 50mm");
    fov = 2 * std::atan(18.0 / mm) * 180 / kPiDouble;
  }
  if (!(fov > 0 && fov < 180)) throw Error(WhereIs(p, "fov"), "'fov' must be in (0, 180) degrees");
  const std::string axis = p.GetString("fov_axis", "x");
  const double t = std::tan(fov * kPiDouble / 360), w = width, h = height;
  double tan_x;
  if (axis == "x") {
    tan_x = t;
  } else if (axis == "y") {
    tan_x = t * w / h;
  } else if (axis == "diagonal") {
    tan_x = t * w / std::sqrt(w * w + h * h);
  } else if (axis == "smaller") {
    tan_x = w <= h ? t : t * w / h;
  } else if (axis == "larger") {
    tan_x = w >= h ? t : t * w / h;
  } else {
    throw Error(p.LocationOf("fov_axis"), "'fov_axis' must be x, y, diagonal, smaller or larger, got '" + axis + "'");
  }
  const double fov_x = 2 * std::atan(tan_x) * 180 / kPiDouble;
  if (!(fov_x < 180)) throw Error(WhereIs(p, "fov"), "the field of view is too wide");
  return float(fov_x);
}

}  // namespace

void LoadMitsubaSensor(const SceneNode& node, Scene* scene) {
  if (node.type != "perspective") UnknownType(node, "perspective");
  CheckChildren(node, {{"film", 1}, {"sampler", 1}});
  const PropertyList& p = node.properties;
  FilmSize size;
  for (const auto& child : node.children) {
    if (child->tag == "film") size = LoadFilm(*child, scene);
    if (child->tag == "sampler") LoadSampler(*child, scene);
  }
  bool has_sampler = false;
  for (const auto& child : node.children) has_sampler = has_sampler || child->tag == "sampler";
  if (!has_sampler) scene->sample_count = 4;  // Mitsuba's independent sampler's default
  const float fov = HorizontalFov(p, size.width, size.height);
  const float near_clip = p.GetFloat("near_clip", 1e-2f), far_clip = p.GetFloat("far_clip", 1e4f);
  if (!(near_clip > 0) || !(far_clip > near_clip))
    throw Error(node.location, "the sensor needs 0 < near_clip < far_clip");
  for (const char* offset : {"principal_point_offset_x", "principal_point_offset_y"})
    if (p.Has(offset) && p.GetFloat(offset) != 0)
      throw Error(p.LocationOf(offset), "principal point offsets are not supported yet");
  const Transform to_world = CheckedTransform(p, "to_world");
  scene->camera = PerspectiveCamera(size.width, size.height, fov, near_clip, far_clip, to_world);
  RejectUnread(node);
}

}  // namespace lanes
