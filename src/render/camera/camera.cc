#include "render/camera/camera.h"

#include <algorithm>
#include <cmath>

namespace lanes {

double RotationError(const Transform& t) {
  double worst = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      double d = 0;
      for (int r = 0; r < 3; ++r) d += t.matrix()(r, a) * t.matrix()(r, b);
      worst = std::max(worst, std::fabs(d - (a == b ? 1.0 : 0.0)));
    }
  return worst;
}

PerspectiveCamera::PerspectiveCamera(int width, int height, float fov_degrees, float near_clip,
                                     float far_clip, const Transform& to_world, Vec2 principal_point_offset)
    : width_(width), height_(height), fov_(fov_degrees), near_clip_(near_clip),
      far_clip_(far_clip), principal_point_offset_(principal_point_offset), to_world_(to_world) {
  inv_cot_ = std::tan(0.5f * fov_degrees * kPi / 180.0f);
  aspect_ = float(width) / float(height);
  origin_ = to_world_.ApplyPoint(Vec3(0, 0, 0));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) linear_[3 * r + c] = float(to_world_.matrix()(r, c));
  // Orthonormal columns (lookat gives these) need no renormalisation after the transform.
  rigid_ = RotationError(to_world_) < 1e-6;
  batch_.width = float(width_);
  batch_.height = float(height_);
  batch_.inv_cot = inv_cot_;
  batch_.aspect = aspect_;
  batch_.offset_x = principal_point_offset_.x;
  batch_.offset_y = principal_point_offset_.y;
  for (int i = 0; i < 9; ++i) batch_.linear[i] = linear_[i];
  batch_.origin[0] = origin_.x;
  batch_.origin[1] = origin_.y;
  batch_.origin[2] = origin_.z;
  batch_.near_clip = near_clip_;
  batch_.far_clip = far_clip_;
  batch_.rigid = rigid_;
}

void PerspectiveCamera::GenerateRays(std::span<const Vec2> s, RayBatch* rays, size_t offset) const {
  RayBatch& r = *rays;
  GeneratePinholeRays(batch_, s,
                      {r.ox.data() + offset, r.oy.data() + offset, r.oz.data() + offset, r.dx.data() + offset,
                       r.dy.data() + offset, r.dz.data() + offset, r.tnear.data() + offset,
                       r.tfar.data() + offset});
}

Ray PerspectiveCamera::GenerateRay(Vec2 s) const {
  // 2·(sx/W + 0) rounds exactly as Nori's 2·sx/W (doubling is exact), so a zero offset
  // keeps Nori's rays bit for bit.
  const float u = s.x / float(width_) + principal_point_offset_.x;
  const float v = s.y / float(height_) + principal_point_offset_.y;
  Vec3 d((1.0f - 2.0f * u) * inv_cot_, (1.0f - 2.0f * v) * inv_cot_ / aspect_, 1.0f);
  // d has z = 1, so the unit direction's z is 1/|d| and [near, far]/dz = [near, far]·|d|.
  const float length = Length(d);
  d = d * (1.0f / length);
  const float* m = linear_;
  Vec3 w(m[0] * d.x + m[1] * d.y + m[2] * d.z, m[3] * d.x + m[4] * d.y + m[5] * d.z,
         m[6] * d.x + m[7] * d.y + m[8] * d.z);
  if (!rigid_) w = Normalize(w);
  Ray ray;
  ray.origin = origin_;
  ray.direction = w;
  ray.tnear = near_clip_ * length;
  ray.tfar = far_clip_ * length;
  return ray;
}

}  // namespace lanes
