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
}

Ray PerspectiveCamera::GenerateRay(Vec2 s) const {
  Vec3 d((1.0f - 2.0f * s.x / float(width_)) * inv_cot_,
         (1.0f - 2.0f * s.y / float(height_)) * inv_cot_ / aspect_, 1.0f);
  d = Normalize(d);
  const float inv_z = 1.0f / d.z;
  Ray ray;
  ray.origin = origin_;
  ray.direction = Normalize(to_world_.ApplyVector(d));
  ray.tnear = near_clip_ * inv_z;
  ray.tfar = far_clip_ * inv_z;
  return ray;
}

}  // namespace lanes
