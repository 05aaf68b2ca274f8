// LoadEmitter: an <emitter> node to an EmitterDesc, with every value checked where it is read
// so that errors point at the offending property.

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "core/log.h"
#include "render/lights/emitter.h"
#include "scene/scene_node.h"

namespace lanes {
namespace {

std::string FormatColor(Vec3 c) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", c.x, c.y, c.z);
  return buf;
}

/// A required colour whose components are all finite and >= 0 (zero is allowed: a light
/// switched off is still a valid scene).
Vec3 NonNegativeColor(const PropertyList& props, const char* name, const std::string& type) {
  const Vec3 c = props.GetColor(name);
  if (!IsFinite(c) || c.x < 0 || c.y < 0 || c.z < 0)
    throw Error(props.LocationOf(name),
                type + " emitter '" + name + "' must be finite and non-negative, got " + FormatColor(c));
  return c;
}

/// The optional transform `name`, which must be a rotation: lights at infinity are directions
/// only, and a scale or shear would break the solid-angle densities. A translation (e.g. from a
/// lookat with an origin) is accepted and has no effect.
Transform RotationTransform(const PropertyList& props, const char* name, const std::string& type) {
  if (!props.Has(name)) return Transform();
  const Matrix4 m = props.GetTransform(name);
  const std::string what = type + " emitter '" + name + "' must be a rotation";
  // Tolerance for the orthonormality check: the scene's operations are composed in double, so
  // rotations come out exact to ~1e-15; 1e-4 only forgives values typed with few digits.
  constexpr double kTolerance = 1e-4;
  if (std::fabs(m(3, 0)) > 0 || std::fabs(m(3, 1)) > 0 || std::fabs(m(3, 2)) > 0 || !(m(3, 3) == 1.0))
    throw Error(props.LocationOf(name), what + " (it has a projective part)");
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double dot = 0;  // column i · column j
      for (int k = 0; k < 3; ++k) dot += m(k, i) * m(k, j);
      if (!(std::fabs(dot - (i == j ? 1.0 : 0.0)) <= kTolerance))
        throw Error(props.LocationOf(name), what + " (it scales or shears)");
    }
  if (!(m.LinearDeterminant() > 0)) throw Error(props.LocationOf(name), what + " (it mirrors)");
  Transform t;
  LANES_CHECK(Transform::FromMatrix(m, &t));
  return t;
}

std::shared_ptr<const RgbImage> LoadEnvironmentImage(const SceneNode& node) {
  const PropertyList& p = node.properties;
  std::filesystem::path file = p.GetString("filename");
  if (file.is_relative()) file = std::filesystem::path(node.base_directory) / file;
  const std::string path = file.lexically_normal().string();
  auto image = std::make_shared<RgbImage>();
  std::string ext = file.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  try {
    // A PNG is sRGB-encoded and decoded to linear, as Mitsuba loads its envmaps' images.
    *image = ext == ".png" ? ReadPng(path) : ReadExr(path);
  } catch (const Error& e) {
    throw Error(p.LocationOf("filename"), std::string("envmap: ") + e.what());  // e names the file
  }
  if (image->width <= 0 || image->height <= 0 || image->rgb.size() != size_t(image->width) * image->height * 3)
    throw Error(p.LocationOf("filename"), "envmap image '" + path + "' is empty");
  size_t negative = 0;
  for (size_t i = 0; i < image->rgb.size(); ++i) {
    float& v = image->rgb[i];
    if (!std::isfinite(v)) {
      const size_t pixel = i / 3;
      throw Error(p.LocationOf("filename"), "envmap image '" + path + "' has a non-finite value at pixel (" +
                                                std::to_string(pixel % image->width) + ", " +
                                                std::to_string(pixel / image->width) + ")");
    }
    // Small negative values are common in filtered or resampled HDR images; light cannot be
    // negative, so they become zero (with a warning, since it changes the image).
    if (v < 0) {
      v = 0;
      ++negative;
    }
  }
  if (negative > 0)
    Warn(p.LocationOf("filename").ToString() + ": envmap image '" + path + "' has " + std::to_string(negative) +
         " negative values; they are treated as 0");
  return image;
}

}  // namespace

EmitterDesc LoadEmitter(const SceneNode& node) {
  if (!node.children.empty())
    throw Error(node.children.front()->location,
                "<" + node.children.front()->tag + "> is not allowed inside <emitter>");
  const PropertyList& p = node.properties;
  EmitterDesc desc;
  desc.location = node.location;
  if (node.type == "area") {
    desc.type = EmitterType::kArea;
    desc.radiance = NonNegativeColor(p, "radiance", node.type);
  } else if (node.type == "point") {
    desc.type = EmitterType::kPoint;
    // Required, as in Nori: a light at a default origin is more likely a forgotten line.
    desc.position = p.GetPoint("position");
    if (!IsFinite(desc.position)) throw Error(p.LocationOf("position"), "point emitter 'position' must be finite");
    desc.power = NonNegativeColor(p, "power", node.type);
  } else if (node.type == "distantdisk") {
    desc.type = EmitterType::kDistantDisk;
    desc.radiance = NonNegativeColor(p, "radiance", node.type);
    // Required, as Nori's scenes always give it; 180 makes a constant environment.
    desc.theta_a = p.GetFloat("thetaA");
    if (!(desc.theta_a > 0.0f && desc.theta_a <= 180.0f))
      throw Error(p.LocationOf("thetaA"),
                  "distantdisk emitter 'thetaA' must be in (0, 180] degrees, got " + std::to_string(desc.theta_a));
    desc.to_world = RotationTransform(p, "toWorld", node.type);
  } else if (node.type == "envmap") {
    desc.type = EmitterType::kEnvMap;
    desc.scale = p.GetFloat("scale", 1.0f);
    if (!(desc.scale >= 0.0f) || !std::isfinite(desc.scale))
      throw Error(p.LocationOf("scale"),
                  "envmap emitter 'scale' must be finite and non-negative, got " + std::to_string(desc.scale));
    desc.to_world = RotationTransform(p, "toWorld", node.type);
    desc.image = LoadEnvironmentImage(node);
  } else {
    throw Error(node.location,
                "unknown emitter type '" + node.type + "' (expected area, point, distantdisk or envmap)");
  }
  return desc;
}

}  // namespace lanes
