#include "core/transform.h"

#include <cmath>

namespace lanes {

Matrix4 Matrix4::operator*(const Matrix4& o) const {
  Matrix4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += (*this)(i, k) * o(k, j);
      r(i, j) = s;
    }
  return r;
}

double Matrix4::LinearDeterminant() const {
  const Matrix4& m = *this;
  return m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
                     m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
                     m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
}

Matrix4 Matrix4::Transposed() const {
  Matrix4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r(i, j) = (*this)(j, i);
  return r;
}

bool Matrix4::Inverse(Matrix4* out) const {
  // Gauss-Jordan elimination with partial pivoting.
  double a[4][8];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      a[i][j] = (*this)(i, j);
      a[i][j + 4] = i == j ? 1.0 : 0.0;
    }
  for (int c = 0; c < 4; ++c) {
    int pivot = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::fabs(a[r][c]) > std::fabs(a[pivot][c])) pivot = r;
    if (!(std::fabs(a[pivot][c]) > 1e-300)) return false;
    if (pivot != c)
      for (int j = 0; j < 8; ++j) std::swap(a[c][j], a[pivot][j]);
    double inv = 1.0 / a[c][c];
    for (int j = 0; j < 8; ++j) a[c][j] *= inv;
    for (int r = 0; r < 4; ++r) {
      if (r == c) continue;
      double f = a[r][c];
      if (f == 0) continue;
      for (int j = 0; j < 8; ++j) a[r][j] -= f * a[c][j];
    }
  }
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) (*out)(i, j) = a[i][j + 4];
  for (double v : out->m)
    if (!std::isfinite(v)) return false;
  return true;
}

bool Transform::FromMatrix(const Matrix4& m, Transform* out) {
  Matrix4 inv;
  if (!m.Inverse(&inv)) return false;
  out->m_ = m;
  out->inv_ = inv;
  return true;
}

Vec3 Transform::ApplyPoint(Vec3 p) const {
  const Matrix4& a = m_;
  double x = a(0, 0) * p.x + a(0, 1) * p.y + a(0, 2) * p.z + a(0, 3);
  double y = a(1, 0) * p.x + a(1, 1) * p.y + a(1, 2) * p.z + a(1, 3);
  double z = a(2, 0) * p.x + a(2, 1) * p.y + a(2, 2) * p.z + a(2, 3);
  double w = a(3, 0) * p.x + a(3, 1) * p.y + a(3, 2) * p.z + a(3, 3);
  return {float(x / w), float(y / w), float(z / w)};
}

Vec3 Transform::ApplyVector(Vec3 v) const {
  const Matrix4& a = m_;
  return {float(a(0, 0) * v.x + a(0, 1) * v.y + a(0, 2) * v.z),
          float(a(1, 0) * v.x + a(1, 1) * v.y + a(1, 2) * v.z),
          float(a(2, 0) * v.x + a(2, 1) * v.y + a(2, 2) * v.z)};
}

Vec3 Transform::ApplyNormal(Vec3 n) const {
  // (M^-1)^T n: index the inverse transposed.
  const Matrix4& a = inv_;
  return {float(a(0, 0) * n.x + a(1, 0) * n.y + a(2, 0) * n.z),
          float(a(0, 1) * n.x + a(1, 1) * n.y + a(2, 1) * n.z),
          float(a(0, 2) * n.x + a(1, 2) * n.y + a(2, 2) * n.z)};
}

Transform Transform::operator*(const Transform& o) const {
  Transform r;
  r.m_ = m_ * o.m_;
  r.inv_ = o.inv_ * inv_;
  return r;
}

Matrix4 TranslateMatrix(Vec3 t) {
  Matrix4 r;
  r(0, 3) = t.x;
  r(1, 3) = t.y;
  r(2, 3) = t.z;
  return r;
}

Matrix4 ScaleMatrix(Vec3 s) {
  Matrix4 r;
  r(0, 0) = s.x;
  r(1, 1) = s.y;
  r(2, 2) = s.z;
  return r;
}

Matrix4 RotateMatrix(double angle_degrees, Vec3 axis) {
  double len = std::sqrt(double(axis.x) * axis.x + double(axis.y) * axis.y + double(axis.z) * axis.z);
  double x = axis.x / len, y = axis.y / len, z = axis.z / len;
  double a = angle_degrees * M_PI / 180.0;
  double c = std::cos(a), s = std::sin(a), t = 1 - c;
  Matrix4 r;  // Rodrigues' rotation formula.
  r(0, 0) = t * x * x + c;     r(0, 1) = t * x * y - s * z; r(0, 2) = t * x * z + s * y;
  r(1, 0) = t * x * y + s * z; r(1, 1) = t * y * y + c;     r(1, 2) = t * y * z - s * x;
  r(2, 0) = t * x * z - s * y; r(2, 1) = t * y * z + s * x; r(2, 2) = t * z * z + c;
  return r;
}

bool LookAtMatrix(Vec3 origin, Vec3 target, Vec3 up, Matrix4* out) {
  auto normalize = [](double v[3]) {
    double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(l > 0) || !std::isfinite(l)) return false;
    for (int i = 0; i < 3; ++i) v[i] /= l;
    return true;
  };
  auto cross = [](const double a[3], const double b[3], double r[3]) {
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
  };
  double dir[3] = {double(target.x) - origin.x, double(target.y) - origin.y,
                   double(target.z) - origin.z};
  double u[3] = {up.x, up.y, up.z};
  double left[3], new_up[3];
  if (!normalize(dir) || !normalize(u)) return false;
  cross(u, dir, left);
  if (!normalize(left)) return false;
  cross(dir, left, new_up);
  if (!normalize(new_up)) return false;
  Matrix4 r;
  for (int i = 0; i < 3; ++i) {
    r(i, 0) = left[i];
    r(i, 1) = new_up[i];
    r(i, 2) = dir[i];
  }
  r(0, 3) = origin.x;
  r(1, 3) = origin.y;
  r(2, 3) = origin.z;
  *out = r;
  return true;
}

BBox TransformBox(const BBox& local, const Transform& t) {
  BBox world;
  if (local.Empty()) return world;
  for (int c = 0; c < 8; ++c) {
    world.Extend(t.ApplyPoint(Vec3((c & 1) ? local.max.x : local.min.x, (c & 2) ? local.max.y : local.min.y,
                                   (c & 4) ? local.max.z : local.min.z)));
  }
  return world;
}

}  // namespace lanes
