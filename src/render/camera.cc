#include "render/camera.h"

#include <cmath>

namespace lanes {

PerspectiveCamera::PerspectiveCamera(int width, int height, float fov_degrees, float near_clip,
                                     float far_clip, const Transform& to_world)
    : width_(width), height_(height), fov_(fov_degrees), near_clip_(near_clip),
      far_clip_(far_clip), to_world_(to_world) {
  inv_cot_ = std::tan(0.5f * fov_degrees * kPi / 180.0f);
  aspect_ = float(width) / float(height);
  origin_ = to_world_.ApplyPoint(Vec3(0, 0, 0));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) linear_[3 * r + c] = float(to_world_.matrix()(r, c));
}

Ray PerspectiveCamera::GenerateRay(Vec2 s) const {
  Vec3 d((1.0f - 2.0f * s.x / float(width_)) * inv_cot_,
         (1.0f - 2.0f * s.y / float(height_)) * inv_cot_ / aspect_, 1.0f);
  d = Normalize(d);
  const float inv_z = 1.0f / d.z;
  Ray ray;
  ray.origin = origin_;
  const float* m = linear_;
  ray.direction = Normalize(Vec3(m[0] * d.x + m[1] * d.y + m[2] * d.z, m[3] * d.x + m[4] * d.y + m[5] * d.z,
                                 m[6] * d.x + m[7] * d.y + m[8] * d.z));
  ray.tnear = near_clip_ * inv_z;
  ray.tfar = far_clip_ * inv_z;
  return ray;
}

}  // namespace lanes
