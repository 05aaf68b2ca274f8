#include "geometry/analytic_shape.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace lanes {
namespace {

constexpr double kPiD = 3.141592653589793238462643383279;
constexpr double kTwoPiD = 2.0 * kPiD;
// How far from a similarity (as a fraction of the scale) a sphere's or tube's transform may
// be: float scene values composed in double land well inside it.
constexpr double kShapeTolerance = 1e-5;

[[noreturn]] void Fail(const SourceLocation& where, const std::string& message) {
  if (where.file.empty()) throw Error(message);
  throw Error(where, message);
}

struct Vec3d {
  double x, y, z;
};
double Dot(const Vec3d& a, const Vec3d& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double Norm(const Vec3d& a) { return std::sqrt(Dot(a, a)); }
Vec3d Cross(const Vec3d& a, const Vec3d& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// Column c (0..3) of the matrix's affine part.
Vec3d Column(const Matrix4& m, int c) { return {m(0, c), m(1, c), m(2, c)}; }
Vec3d LinearTimes(const Matrix4& m, const Vec3d& v) {
  return {m(0, 0) * v.x + m(0, 1) * v.y + m(0, 2) * v.z, m(1, 0) * v.x + m(1, 1) * v.y + m(1, 2) * v.z,
          m(2, 0) * v.x + m(2, 1) * v.y + m(2, 2) * v.z};
}
Vec3 ToFloat(const Vec3d& v) { return {float(v.x), float(v.y), float(v.z)}; }
Vec3 UnitFloat(const Vec3d& v) {
  const double n = Norm(v);
  return ToFloat({v.x / n, v.y / n, v.z / n});
}

bool IsAffine(const Matrix4& m) { return m(3, 0) == 0 && m(3, 1) == 0 && m(3, 2) == 0 && m(3, 3) == 1; }

bool Finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Transform Compose(const Transform& to_world, const Matrix4& local, const SourceLocation& where,
                  const char* what) {
  if (!IsAffine(to_world.matrix())) Fail(where, std::string(what) + ": to_world must be affine");
  Transform local_t;
  if (!Transform::FromMatrix(local, &local_t)) Fail(where, std::string(what) + ": degenerate shape");
  Transform out;
  if (!Transform::FromMatrix(to_world.matrix() * local_t.matrix(), &out))
    Fail(where, std::string(what) + ": to_world is not invertible");
  return out;
}

/// The largest relative departure of columns c0, c1 (and c2 if `all_three`) from equal
/// length and mutual orthogonality: 0 for a similarity.
double SimilarityError(const Matrix4& m, bool all_three) {
  const Vec3d c[3] = {Column(m, 0), Column(m, 1), Column(m, 2)};
  const int n = all_three ? 3 : 2;
  const double s = Norm(c[0]);
  double err = 0;
  for (int i = 0; i < n; ++i) {
    err = std::max(err, std::fabs(Norm(c[i]) - s) / s);
    for (int j = i + 1; j < 3; ++j) err = std::max(err, std::fabs(Dot(c[i], c[j])) / (s * Norm(c[j])));
  }
  return err;
}

/// Outward rounding of a double box to float.
BBox RoundOut(const Vec3d& lo, const Vec3d& hi) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const auto down = [](double x) { return std::nextafter(float(x), -kInf); };
  const auto up = [](double x) { return std::nextafter(float(x), kInf); };
  BBox b;
  b.min = {down(lo.x), down(lo.y), down(lo.z)};
  b.max = {up(hi.x), up(hi.y), up(hi.z)};
  return b;
}

double TurnOf(double x, double y) {
  double phi = std::atan2(y, x);
  if (phi < 0) phi += kTwoPiD;
  return phi / kTwoPiD;
}

}  // namespace

AnalyticShape AnalyticShape::Sphere(Vec3 center, float radius, const Transform& to_world,
                                    bool flip_normals, const SourceLocation& where) {
  if (!(radius > 0.0f) || !std::isfinite(radius))
    Fail(where, "sphere: radius must be positive and finite, not " + std::to_string(radius));
  if (!Finite(center)) Fail(where, "sphere: center must be finite");
  AnalyticShape s;
  s.kind = ShapeKind::kSphere;
  s.flip_normals = flip_normals;
  s.to_world = Compose(to_world, TranslateMatrix(center) * ScaleMatrix(Vec3(radius)), where, "sphere");
  if (SimilarityError(s.to_world.matrix(), true) > kShapeTolerance)
    Fail(where, "sphere: to_world must be a rotation, uniform scale and translation (it would make an ellipsoid)");
  return s;
}

AnalyticShape AnalyticShape::Disk(const Transform& to_world, bool flip_normals, const SourceLocation& where) {
  AnalyticShape s;
  s.kind = ShapeKind::kDisk;
  s.flip_normals = flip_normals;
  s.to_world = Compose(to_world, Matrix4::Identity(), where, "disk");
  return s;
}

AnalyticShape AnalyticShape::Cylinder(Vec3 p0, Vec3 p1, float radius, const Transform& to_world,
                                      bool flip_normals, const SourceLocation& where) {
  if (!(radius > 0.0f) || !std::isfinite(radius))
    Fail(where, "cylinder: radius must be positive and finite, not " + std::to_string(radius));
  if (!Finite(p0) || !Finite(p1)) Fail(where, "cylinder: p0 and p1 must be finite");
  const Vec3d axis = {double(p1.x) - p0.x, double(p1.y) - p0.y, double(p1.z) - p0.z};
  const double length = Norm(axis);
  if (!(length > 0)) Fail(where, "cylinder: p0 and p1 must differ");
  // Mitsuba 3 places the tube by the frame of its axis (Duff et al. 2017, "Building an
  // Orthonormal Basis, Revisited"), which also fixes where its u = 0 lies.
  const Vec3d n = {axis.x / length, axis.y / length, axis.z / length};
  const double sign = std::copysign(1.0, n.z);
  const double a = -1.0 / (sign + n.z), b = n.x * n.y * a;
  const Vec3d fs = {1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x};
  const Vec3d ft = {b, sign + n.y * n.y * a, -n.y};
  Matrix4 local;
  const Vec3d cols[3] = {fs, ft, n};
  const double scale[3] = {radius, radius, length};
  for (int c = 0; c < 3; ++c) {
    local(0, c) = cols[c].x * scale[c];
    local(1, c) = cols[c].y * scale[c];
    local(2, c) = cols[c].z * scale[c];
  }
  local(0, 3) = p0.x;
  local(1, 3) = p0.y;
  local(2, 3) = p0.z;
  AnalyticShape s;
  s.kind = ShapeKind::kCylinder;
  s.flip_normals = flip_normals;
  s.to_world = Compose(to_world, local, where, "cylinder");
  const Matrix4& m = s.to_world.matrix();
  const Vec3d c0 = Column(m, 0), c1 = Column(m, 1), c2 = Column(m, 2);
  const double r = Norm(c0);
  const bool circular = SimilarityError(m, false) <= kShapeTolerance &&
                        std::fabs(Dot(c0, c2)) <= kShapeTolerance * r * Norm(c2) &&
                        std::fabs(Dot(c1, c2)) <= kShapeTolerance * r * Norm(c2);
  if (!circular) Fail(where, "cylinder: to_world must keep the tube circular (no shear, equal scale across its axis)");
  return s;
}

BBox AnalyticShape::Bounds() const {
  const Matrix4& m = to_world.matrix();
  const Vec3d c0 = Column(m, 0), c1 = Column(m, 1), c2 = Column(m, 2), o = Column(m, 3);
  Vec3d lo, hi;
  if (kind == ShapeKind::kSphere) {
    const double r = Norm(c0);
    lo = {o.x - r, o.y - r, o.z - r};
    hi = {o.x + r, o.y + r, o.z + r};
  } else {
    // An ellipse with axes c0, c1 reaches sqrt(c0_i^2 + c1_i^2) from its centre along axis i.
    const Vec3d e = {std::hypot(c0.x, c1.x), std::hypot(c0.y, c1.y), std::hypot(c0.z, c1.z)};
    const Vec3d end = kind == ShapeKind::kCylinder ? Vec3d{o.x + c2.x, o.y + c2.y, o.z + c2.z} : o;
    lo = {std::min(o.x, end.x) - e.x, std::min(o.y, end.y) - e.y, std::min(o.z, end.z) - e.z};
    hi = {std::max(o.x, end.x) + e.x, std::max(o.y, end.y) + e.y, std::max(o.z, end.z) + e.z};
  }
  return RoundOut(lo, hi);
}

double AnalyticShape::SurfaceArea() const {
  const Matrix4& m = to_world.matrix();
  const Vec3d c0 = Column(m, 0), c1 = Column(m, 1), c2 = Column(m, 2);
  switch (kind) {
    case ShapeKind::kSphere:
      return 4.0 * kPiD * Dot(c0, c0);
    case ShapeKind::kDisk:
      return kPiD * Norm(Cross(c0, c1));
    case ShapeKind::kCylinder:
      return kTwoPiD * Norm(c0) * Norm(c2);
  }
  return 0.0;
}

void AnalyticShape::ObjectPoint(float hit_u, float hit_v, double out[3]) const {
  if (kind == ShapeKind::kDisk) {
    out[0] = hit_u;
    out[1] = hit_v;
    out[2] = 0.0;
    return;
  }
  const double phi = kTwoPiD * double(hit_u);
  if (kind == ShapeKind::kSphere) {
    const double theta = kPiD * double(hit_v);
    out[0] = std::sin(theta) * std::cos(phi);
    out[1] = std::sin(theta) * std::sin(phi);
    out[2] = std::cos(theta);
  } else {
    out[0] = std::cos(phi);
    out[1] = std::sin(phi);
    out[2] = hit_v;
  }
}

ShapeSurface AnalyticShape::SampleUniform(Vec2 u) const {
  switch (kind) {
    case ShapeKind::kSphere: {
      // z uniform in [-1, 1] is uniform by area (Archimedes); theta = acos(z).
      const double z = 1.0 - 2.0 * double(u.x);
      return SurfaceAt(u.y, float(std::acos(std::clamp(z, -1.0, 1.0)) / kPiD));
    }
    case ShapeKind::kDisk: {
      const double r = std::sqrt(double(u.x)), phi = kTwoPiD * double(u.y);
      return SurfaceAt(float(r * std::cos(phi)), float(r * std::sin(phi)));
    }
    default:
      return SurfaceAt(u.y, u.x);
  }
}

ShapeSurface AnalyticShape::SurfaceAt(float hit_u, float hit_v) const {
  double q[3];
  ObjectPoint(hit_u, hit_v, q);
  const Matrix4& m = to_world.matrix();
  const Vec3d local = {q[0], q[1], q[2]};
  const Vec3d lin = LinearTimes(m, local);
  ShapeSurface s;
  s.p = ToFloat({lin.x + m(0, 3), lin.y + m(1, 3), lin.z + m(2, 3)});
  Vec3d n;
  // dp/du and dp/dv in object space, as Mitsuba's shapes define them (sphere.cpp, disk.cpp,
  // cylinder.cpp compute_surface_interaction), then through the linear part of to_world.
  Vec3d du, dv;
  const double rd = std::hypot(q[0], q[1]);
  const double cos_phi = rd > 0 ? q[0] / rd : 1.0, sin_phi = rd > 0 ? q[1] / rd : 0.0;
  switch (kind) {
    case ShapeKind::kSphere:
      n = lin;  // a similarity: the radial direction
      s.uv = Vec2(hit_u, hit_v);
      du = {-kTwoPiD * q[1], kTwoPiD * q[0], 0.0};
      dv = rd > 0 ? Vec3d{kPiD * q[2] * cos_phi, kPiD * q[2] * sin_phi, -kPiD * rd} : Vec3d{kPiD, 0.0, 0.0};
      break;
    case ShapeKind::kDisk: {
      const Matrix4& inv = to_world.inverse_matrix();
      n = {inv(2, 0), inv(2, 1), inv(2, 2)};  // the inverse transpose's image of +z
      s.uv = Vec2(float(rd), float(TurnOf(q[0], q[1])));
      du = {cos_phi, sin_phi, 0.0};
      dv = {-sin_phi, cos_phi, 0.0};  // Mitsuba's, unit length (not the true 2 pi r)
      break;
    }
    default:
      n = Cross(LinearTimes(m, {-q[1], q[0], 0.0}), Column(m, 2));
      s.uv = Vec2(hit_u, hit_v);
      du = {-kTwoPiD * q[1], kTwoPiD * q[0], 0.0};
      dv = {0.0, 0.0, 1.0};
      break;
  }
  s.dp_du = ToFloat(LinearTimes(m, du));
  s.dp_dv = ToFloat(LinearTimes(m, dv));
  s.n = UnitFloat(n);
  if (flip_normals) s.n = -s.n;
  return s;
}

}  // namespace lanes
