#pragma once
// 4x4 affine/projective transforms, kept in double so that composing many scene-file
// operations does not accumulate float error; applied to float points at load time.

#include <array>

#include "core/bbox.h"
#include "core/vec.h"

namespace lanes {

/// A row-major 4x4 matrix.
struct Matrix4 {
  std::array<double, 16> m{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

  static Matrix4 Identity() { return {}; }
  double operator()(int r, int c) const { return m[r * 4 + c]; }
  double& operator()(int r, int c) { return m[r * 4 + c]; }
  Matrix4 operator*(const Matrix4& o) const;
  Matrix4 Transposed() const;
  /// Determinant of the upper-left 3x3 (linear) part: negative when the map mirrors.
  double LinearDeterminant() const;
  /// The inverse; returns false (and leaves *out alone) when the matrix is singular.
  bool Inverse(Matrix4* out) const;
};

/// A transform and its inverse, as Nori keeps them.
class Transform {
 public:
  Transform() = default;
  /// Fails (returns false) when the matrix is not invertible.
  static bool FromMatrix(const Matrix4& m, Transform* out);

  const Matrix4& matrix() const { return m_; }
  const Matrix4& inverse_matrix() const { return inv_; }

  Vec3 ApplyPoint(Vec3 p) const;    ///< with the projective divide
  Vec3 ApplyVector(Vec3 v) const;   ///< linear part only
  Vec3 ApplyNormal(Vec3 n) const;   ///< inverse transpose, not normalised

  Transform operator*(const Transform& o) const;

 private:
  Matrix4 m_;
  Matrix4 inv_;
};

/// The box of `local` seen through `t`: its eight corners' box; empty stays empty.
BBox TransformBox(const BBox& local, const Transform& t);

Matrix4 TranslateMatrix(Vec3 t);
Matrix4 ScaleMatrix(Vec3 s);
/// Rotation by angle_degrees about axis (normalised here), right-handed.
Matrix4 RotateMatrix(double angle_degrees, Vec3 axis);
/// Nori's lookat: columns left, newUp, dir, origin. Returns false if degenerate.
bool LookAtMatrix(Vec3 origin, Vec3 target, Vec3 up, Matrix4* out);

}  // namespace lanes
