#pragma once
// Nori's perspective camera.

#include <span>

#include "core/ray_batch.h"
#include "core/transform.h"
#include "core/vec.h"
#include "simd/camera_rays.h"

namespace lanes {

/// Pinhole camera looking down +z in camera space, with Nori's image-plane mapping:
/// pixel-space sample (sx, sy) gives the camera-space direction
/// ((1 − 2·(sx/W + px))/c, (1 − 2·(sy/H + py))/(a·c), 1), c = cot(fov/2), a = W/H, where
/// (px, py) is the principal point offset (0 for Nori). That is Nori's sampleToCamera
/// (scale(−½, −½a, 1)·translate(−1, −1/a, 0)·perspective)⁻¹, so the image's left edge looks
/// along lookat's `left` column. Mitsuba 3's perspective_projection is the same matrix, and
/// its sample_ray adds the principal point offset, a fraction of the film, to the sample's
/// film fraction as here: a Mitsuba camera maps pixels to directions exactly as Nori's.
class PerspectiveCamera {
 public:
  PerspectiveCamera() = default;
  /// fov_degrees is the horizontal field of view; to_world is camera-to-world;
  /// principal_point_offset is Mitsuba's principal_point_offset_x/y (fractions of the image).
  PerspectiveCamera(int width, int height, float fov_degrees, float near_clip, float far_clip,
                    const Transform& to_world, Vec2 principal_point_offset = Vec2(0, 0));

  int width() const { return width_; }
  int height() const { return height_; }
  float fov() const { return fov_; }
  float near_clip() const { return near_clip_; }
  float far_clip() const { return far_clip_; }
  const Transform& to_world() const { return to_world_; }
  Vec2 principal_point_offset() const { return principal_point_offset_; }

  /// The ray through pixel-space position (sx, sy) in [0, W] x [0, H]; its direction is
  /// normalised and [tnear, tfar] = [nearClip, farClip] / dz (dz: camera-space z of the unit direction).
  Ray GenerateRay(Vec2 pixel_sample) const;
  /// GenerateRay(pixel_samples[i]) into rays element offset + i, for every i, bit-identical
  /// but vectorised over the samples. rays must hold offset + pixel_samples.size() rays.
  void GenerateRays(std::span<const Vec2> pixel_samples, RayBatch* rays, size_t offset = 0) const;

 private:
  int width_ = 1280, height_ = 720;
  float fov_ = 30, near_clip_ = 1e-4f, far_clip_ = 1e4f;
  float inv_cot_ = 0, aspect_ = 1;
  Vec2 principal_point_offset_{0, 0};
  Transform to_world_;
  Vec3 origin_;
  float linear_[9];  // to_world's 3x3 part in float: GenerateRay runs once per sample
  bool rigid_ = false;  // linear_ is a rotation, so it keeps unit vectors unit
  PinholeCamera batch_;  // the same, for GenerateRays' kernel
};

/// The largest deviation of t's 3x3 part from orthonormal columns (0 for a rotation):
/// |cᵢ·cⱼ − δᵢⱼ| over the column pairs.
double RotationError(const Transform& t);

}  // namespace lanes
