#pragma once
// The camera a render uses: Nori's perspective camera, or one of Mitsuba 3's sensors
// (perspective, orthographic, thinlens) made from a CameraDesc.

#include <span>

#include "core/ray_batch.h"
#include "core/vec.h"
#include "render/camera/camera.h"
#include "render/camera/camera_desc.h"

namespace lanes {

/// Rays through pixel-space positions (sx, sy) in [0, W] x [0, H] (pixel (i, j) covers
/// [i, i+1] x [j, j+1], top row first). Perspective rays come from PerspectiveCamera and its
/// batch kernel, bit for bit; orthographic and thinlens rays from a scalar loop.
class Camera {
 public:
  /// Nori's default perspective camera.
  Camera() = default;
  /// Nori's camera, its rays unchanged.
  explicit Camera(const PerspectiveCamera& perspective) : perspective_(perspective) {}
  /// The camera desc describes, as Mitsuba 3 defines it. Throws Error saying which value is
  /// wrong (size, fov, clip planes, aperture, focus distance, a scaled perspective to_world).
  static Camera FromDesc(const CameraDesc& desc);

  CameraKind kind() const { return kind_; }
  int width() const { return perspective_.width(); }
  int height() const { return perspective_.height(); }
  /// Thinlens: GenerateRays needs a lens sample per ray (two numbers in [0, 1)).
  bool needs_lens_samples() const { return kind_ == CameraKind::kThinLens; }
  /// The image plane: the perspective camera itself, or thinlens's pinhole counterpart
  /// (same fov and clip planes, aperture radius 0); for orthographic only its size counts.
  const PerspectiveCamera& perspective() const { return perspective_; }

  /// The ray of one sample; `lens` (thinlens only) is a point of [0, 1)² mapped
  /// to the aperture disk.
  ///  perspective: origin at to_world's origin, [tnear, tfar] = [near, far] / (camera-space dz);
  ///  orthographic: origin to_world·((1 − 2·sx/W), (1 − 2·sy/H)·H/W, near), direction
  ///    to_world's +z (normalised), [0, far − near] (Mitsuba's sample_ray);
  ///  thinlens: from the aperture point r·ConcentricDisk(lens) towards the point where the
  ///    pinhole ray through the same pixel position meets the plane z = focus_distance.
  Ray GenerateRay(Vec2 pixel_sample, Vec2 lens = Vec2(0.5f, 0.5f)) const;
  /// GenerateRay(pixel_samples[i], lens[i]) into rays element offset + i; lens may be empty
  /// unless needs_lens_samples(). rays must hold offset + pixel_samples.size() rays.
  void GenerateRays(std::span<const Vec2> pixel_samples, std::span<const Vec2> lens, RayBatch* rays,
                    size_t offset = 0) const;

 private:
  CameraKind kind_ = CameraKind::kPerspective;
  PerspectiveCamera perspective_;
  Transform to_world_;
  Vec3 forward_;  // orthographic: to_world's +z, normalised
  float near_clip_ = 0, far_clip_ = 0, inv_cot_ = 0, aspect_ = 1;
  float aperture_radius_ = 0, focus_distance_ = 0;
};

/// Shirley and Chiu's concentric map of [0, 1)² onto the unit disk ("A Low Distortion Map
/// Between Disk and Square", 1997), as Mitsuba's square_to_uniform_disk_concentric.
Vec2 SquareToConcentricDisk(Vec2 u);

}  // namespace lanes
