#pragma once
// What a scene file says about its camera, in Mitsuba 3's terms (sensors perspective,
// orthographic and thinlens), for MakeCamera to turn into the camera the renderer uses.

#include <optional>

#include "core/transform.h"

namespace lanes {

enum class CameraKind { kPerspective, kOrthographic, kThinLens };

/// The image axis Mitsuba's `fov_axis` measures `fov` along.
enum class FovAxis { kX, kY, kDiagonal, kSmaller, kLarger };

/// A camera with Mitsuba 3's parameters and defaults. All kinds look down +z in camera space
/// with Mitsuba's (and Nori's) image plane: the image's left edge towards camera +x (lookat's
/// `left`), its top row towards +y (lookat's `up`).
struct CameraDesc {
  CameraKind kind = CameraKind::kPerspective;
  int width = 768, height = 576;  ///< the film's full size (hdrfilm's defaults)
  /// perspective, thinlens: the field of view in degrees along fov_axis, in (0, 180); when
  /// absent, focal_length_mm sets it as Mitsuba does.
  std::optional<float> fov;
  FovAxis fov_axis = FovAxis::kX;
  /// Used without `fov`: a 35 mm film equivalent focal length (Mitsuba's "50mm" default),
  /// giving the diagonal field of view 2·atan(√(36² + 24²) / (2·f)).
  float focal_length_mm = 50.0f;
  float near_clip = 1e-2f, far_clip = 1e4f;  ///< 0 < near < far
  /// perspective: Mitsuba's principal_point_offset_x/y, added to the film fraction of every
  /// sample (positive x moves the image centre towards the image's right edge).
  float principal_point_offset_x = 0, principal_point_offset_y = 0;
  /// thinlens: the lens radius (> 0) and the distance of the plane in focus (default
  /// far_clip, Mitsuba's), both in camera space.
  float aperture_radius = 0;
  std::optional<float> focus_distance;
  /// Camera to world. Perspective and thinlens need it rigid (Mitsuba refuses scale);
  /// orthographic takes scale as the view's extent: camera-space x in [−1, 1] and
  /// y in [−H/W, H/W] span the image.
  Transform to_world;
};

/// The horizontal field of view in degrees of `fov_degrees` measured along `axis` on an image
/// of aspect ratio width/height (Mitsuba 3's parse_fov: y gives 2·atan(tan(fov/2)·aspect),
/// diagonal 2·atan(tan(fov/2)/√(1 + 1/aspect²)); smaller and larger pick x or y).
double HorizontalFovDegrees(double fov_degrees, FovAxis axis, double aspect);

/// The diagonal field of view in degrees of a 35 mm equivalent focal length (Mitsuba's).
double FocalLengthDiagonalFovDegrees(double focal_length_mm);

}  // namespace lanes
