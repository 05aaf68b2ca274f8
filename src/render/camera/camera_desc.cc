#include "render/camera/camera_desc.h"

#include <cmath>


namespace lanes {
namespace {

constexpr double kPiD = 3.14159265358979323846;

}  // namespace

double HorizontalFovDegrees(double fov_degrees, FovAxis axis, double aspect) {
  if (axis == FovAxis::kSmaller) axis = aspect > 1 ? FovAxis::kY : FovAxis::kX;
  if (axis == FovAxis::kLarger) axis = aspect > 1 ? FovAxis::kX : FovAxis::kY;
  const double to_rad = kPiD / 180.0, half_tan = std::tan(0.5 * fov_degrees * to_rad);
  switch (axis) {
    case FovAxis::kY:
      return 2.0 * std::atan(half_tan * aspect) / to_rad;
    case FovAxis::kDiagonal:
      // The diagonal's half tangent over √(1 + 1/aspect²) is the width's.
      return 2.0 * std::atan(half_tan / std::sqrt(1.0 + 1.0 / (aspect * aspect))) / to_rad;
    default:
      return fov_degrees;
  }
}

double FocalLengthDiagonalFovDegrees(double focal_length_mm) {
  // A 36 x 24 mm frame's diagonal, as Mitsuba's focal_length parameter assumes.
  return 2.0 * std::atan(std::sqrt(36.0 * 36.0 + 24.0 * 24.0) / (2.0 * focal_length_mm)) * 180.0 / kPiD;
}

}  // namespace lanes
