#include "render/camera/camera_model.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace lanes {
namespace {

std::string Str(double v) { return std::to_string(v); }

}  // namespace

Vec2 SquareToConcentricDisk(Vec2 u) {
  const float a = 2.0f * u.x - 1.0f, b = 2.0f * u.y - 1.0f;
  if (a == 0 && b == 0) return Vec2(0, 0);
  // The square's concentric rings go to circles: radius the larger coordinate's size, angle
  // spread linearly along each ring's edge.
  float r, phi;
  if (std::fabs(a) >= std::fabs(b)) {  // ties as Mitsuba breaks them
    r = a;
    phi = 0.25f * kPi * (b / a);
  } else {
    r = b;
    phi = 0.5f * kPi - 0.25f * kPi * (a / b);
  }
  return Vec2(r * std::cos(phi), r * std::sin(phi));
}

Camera Camera::FromDesc(const CameraDesc& d) {
  if (d.width < 1 || d.height < 1)
    throw Error("camera: film size " + std::to_string(d.width) + "x" + std::to_string(d.height) + " is not positive");
  if (!(d.near_clip > 0) || !(d.far_clip > d.near_clip))
    throw Error("camera: needs 0 < near_clip < far_clip, got " + Str(d.near_clip) + " and " + Str(d.far_clip));
  const double aspect = double(d.width) / double(d.height);
  Camera c;
  c.kind_ = d.kind;
  c.to_world_ = d.to_world;
  c.near_clip_ = d.near_clip;
  c.far_clip_ = d.far_clip;
  if (d.kind != CameraKind::kPerspective && (d.principal_point_offset_x != 0 || d.principal_point_offset_y != 0))
    throw Error("camera: a principal point offset needs a perspective camera");
  float x_fov = 90.0f;  // orthographic: unused but valid for the image-plane camera
  if (d.kind != CameraKind::kOrthographic) {
    if (d.fov && !(*d.fov > 0 && *d.fov < 180)) throw Error("camera: fov must be in (0, 180) degrees, got " + Str(*d.fov));
    if (!d.fov && !(d.focal_length_mm > 0))
      throw Error("camera: focal_length must be positive, got " + Str(d.focal_length_mm) + " mm");
    const double fov = d.fov ? double(*d.fov) : FocalLengthDiagonalFovDegrees(d.focal_length_mm);
    const FovAxis axis = d.fov ? d.fov_axis : FovAxis::kDiagonal;
    x_fov = float(HorizontalFovDegrees(fov, axis, aspect));
    if (!(x_fov > 0 && x_fov < 180))
      throw Error("camera: the horizontal field of view " + Str(x_fov) + " is not in (0, 180) degrees");
    // Mitsuba refuses scale here: it would change the field of view and the clip distances.
    if (RotationError(d.to_world) > 1e-4) throw Error("camera: scale factors in to_world are not allowed");
  }
  if (d.kind == CameraKind::kThinLens) {
    if (!(d.aperture_radius > 0)) throw Error("camera: aperture_radius must be positive, got " + Str(d.aperture_radius));
    c.aperture_radius_ = d.aperture_radius;
    c.focus_distance_ = d.focus_distance ? *d.focus_distance : d.far_clip;
    if (!(c.focus_distance_ > 0)) throw Error("camera: focus_distance must be positive, got " + Str(c.focus_distance_));
  }
  c.perspective_ = PerspectiveCamera(d.width, d.height, x_fov, d.near_clip, d.far_clip, d.to_world,
                                     Vec2(d.principal_point_offset_x, d.principal_point_offset_y));
  c.inv_cot_ = std::tan(0.5f * x_fov * kPi / 180.0f);
  c.aspect_ = float(aspect);
  if (d.kind == CameraKind::kOrthographic) {
    const Vec3 z = d.to_world.ApplyVector(Vec3(0, 0, 1));
    if (!(Length(z) > 0)) throw Error("camera: to_world flattens the viewing direction");
    c.forward_ = Normalize(z);
  }
  return c;
}

Ray Camera::GenerateRay(Vec2 s, Vec2 lens) const {
  if (kind_ == CameraKind::kPerspective) return perspective_.GenerateRay(s);
  // The camera-space image plane of Mitsuba's projection (perspective_projection and
  // orthographic_projection): film fraction u maps to x = 1 − 2u, v to y = (1 − 2v)/aspect.
  const float x = 1.0f - 2.0f * (s.x / float(width())), y = (1.0f - 2.0f * (s.y / float(height()))) / aspect_;
  Ray ray;
  if (kind_ == CameraKind::kOrthographic) {
    ray.origin = to_world_.ApplyPoint(Vec3(x, y, near_clip_));
    ray.direction = forward_;
    ray.tnear = 0.0f;
    ray.tfar = far_clip_ - near_clip_;
    return ray;
  }
  // Thinlens: the pinhole ray's point on the focus plane, seen from a point of the aperture.
  const Vec3 focus = Vec3(x * inv_cot_, y * inv_cot_, 1.0f) * focus_distance_;
  const Vec2 disk = SquareToConcentricDisk(lens);
  const Vec3 aperture(aperture_radius_ * disk.x, aperture_radius_ * disk.y, 0.0f);
  const Vec3 d = Normalize(focus - aperture);
  ray.origin = to_world_.ApplyPoint(aperture);
  ray.direction = Normalize(to_world_.ApplyVector(d));
  ray.tnear = near_clip_ / d.z;
  ray.tfar = far_clip_ / d.z;
  return ray;
}

void Camera::GenerateRays(std::span<const Vec2> s, std::span<const Vec2> lens, RayBatch* rays, size_t offset) const {
  if (kind_ == CameraKind::kPerspective) {
    perspective_.GenerateRays(s, rays, offset);
    return;
  }
  LANES_CHECK(!needs_lens_samples() || lens.size() >= s.size());
  for (size_t i = 0; i < s.size(); ++i)
    rays->Set(offset + i, GenerateRay(s[i], needs_lens_samples() ? lens[i] : Vec2(0.5f, 0.5f)));
}

}  // namespace lanes
