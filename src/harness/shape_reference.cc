#include "harness/shape_reference.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lanes {
namespace {

using Real = long double;

/// The kernels' direction is 1 / (1 / d) through float: within about an ulp per component.
constexpr Real kDirError = 0x1.0p-22L;
/// Float rounding of what the kernels report.
constexpr Real kFloatRound = 0x1.0p-23L;
constexpr Real kPiL = 3.141592653589793238462643383279502884L;
constexpr Real kInfL = std::numeric_limits<Real>::infinity();

struct V3 {
  Real x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(V3 a, Real s) { return {a.x * s, a.y * s, a.z * s}; }
Real Dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Real Len(V3 a) { return std::sqrt(Dot(a, a)); }
V3 Cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

V3 Column(const AnalyticShape& s, int c) {
  const Matrix4& m = s.to_world.matrix();
  return {Real(m(0, c)), Real(m(1, c)), Real(m(2, c))};
}

Real Turn(Real x, Real y) {
  Real phi = std::atan2(y, x);
  if (phi < 0) phi += 2 * kPiL;
  return phi / (2 * kPiL);
}

/// Where a value lies against a boundary known to within `error`.
enum class Side { kIn, kUnsure, kOut };
Side Combine(Side a, Side b) {
  if (a == Side::kOut || b == Side::kOut) return Side::kOut;
  return a == Side::kUnsure || b == Side::kUnsure ? Side::kUnsure : Side::kIn;
}
Side Interval(Real t, Real error, Real tnear, Real tfar) {
  if (t + error < tnear || t - error > tfar) return Side::kOut;
  if (t - error > tnear && t + error < tfar) return Side::kIn;
  return Side::kUnsure;
}
/// x in [lo, hi], x known to within `error`.
Side Within(Real x, Real error, Real lo, Real hi) { return Interval(x, error, lo, hi); }

/// A root before the surface and interval checks.
struct Root {
  ShapeRootAnswer answer;
  Side side;
};

/// Appends the roots a kernel may report, nearest first, up to the first certain one (a
/// kernel reports the first root that passes its checks, so none after it).
void Report(const Root* roots, int n, std::vector<ShapeRootAnswer>* out) {
  for (int i = 0; i < n; ++i) {
    if (roots[i].side == Side::kOut) continue;
    ShapeRootAnswer a = roots[i].answer;
    a.certain = roots[i].side == Side::kIn;
    out->push_back(a);
    if (a.certain) return;
  }
}

}  // namespace

std::vector<ShapeRootAnswer> ReferenceShapeRoots(const AnalyticShape& shape, const double o_in[3],
                                                 const double d_in[3], double tnear_in,
                                                 double tfar_in) {
  std::vector<ShapeRootAnswer> out;
  const V3 o = {o_in[0], o_in[1], o_in[2]}, d = {d_in[0], d_in[1], d_in[2]};
  const Real tnear = tnear_in, tfar = tfar_in;
  const Real dlen = Len(d);
  const V3 c0 = Column(shape, 0), c1 = Column(shape, 1), c2 = Column(shape, 2), c3 = Column(shape, 3);
  Root roots[2];
  int n = 0;
  if (shape.kind == ShapeKind::kDisk) {
    const V3 normal = Cross(c0, c1);
    const Real nd = Dot(normal, d);
    if (nd == 0) return out;  // parallel to the disk's plane
    const Real t = Dot(normal, c3 - o) / nd;
    const Real te = 4 * std::fabs(t) * kDirError * Len(normal) * dlen / std::fabs(nd) + kFloatRound * std::fabs(t);
    const V3 q = o + d * t - c3;
    // q = x c0 + y c1: the normal equations of the disk's two axes.
    const Real g00 = Dot(c0, c0), g01 = Dot(c0, c1), g11 = Dot(c1, c1);
    const Real det = g00 * g11 - g01 * g01;
    const Real r0 = Dot(c0, q), r1 = Dot(c1, q);
    const Real x = (g11 * r0 - g01 * r1) / det, y = (g00 * r1 - g01 * r0) / det;
    // The axes' smallest singular value turns a world error into a local one.
    const Real tr = g00 + g11;
    const Real sigma_min = std::sqrt(std::max<Real>(0, (tr - std::sqrt(std::max<Real>(0, tr * tr - 4 * det))) / 2));
    const Real dp = dlen * te + kDirError * std::fabs(t) * dlen;
    const Real local_error = (sigma_min > 0 ? 2 * dp / sigma_min : kInfL) + kFloatRound;
    Root& r = roots[n++];
    r.answer = {false, double(t), double(x), double(y), double(te), double(local_error), double(local_error), false};
    r.side = Combine(Within(std::hypot(x, y), local_error, -1, 1), Interval(t, te, tnear, tfar));
    Report(roots, n, &out);
    return out;
  }
  const bool sphere = shape.kind == ShapeKind::kSphere;
  const Real radius = Len(c0);
  const Real length = sphere ? 0 : Len(c2);
  // The frame across the axis (the cylinder), or the sphere's rotation.
  const V3 e0 = c0 * (1 / radius), e1 = c1 * (1 / radius), e2 = sphere ? c2 * (1 / radius) : c2 * (1 / length);
  const V3 f = o - c3;
  // The sphere in 3D, the tube in the plane across its axis.
  const V3 f2 = sphere ? f : V3{Dot(f, e0), Dot(f, e1), 0};
  const V3 d2 = sphere ? d : V3{Dot(d, e0), Dot(d, e1), 0};
  const Real a = Dot(d2, d2);
  if (!(a > 0)) return out;  // along the tube's axis
  const Real d2len = std::sqrt(a);
  const Real tc = -Dot(f2, d2) / a;
  const Real h = Len(f2 + d2 * tc);
  // Near the shape a point of the line is within |f| + r (+ length) of the ray's origin; a
  // direction error there moves the line by that much times kDirError.
  const Real reach = Len(f) + radius + length;
  const Real dh = 4 * kDirError * reach + 1e-15L * reach;
  if (h > radius + dh) return out;
  const Side line = h < radius - dh ? Side::kIn : Side::kUnsure;
  const Real rel = kDirError * dlen / d2len;  // relative error of the direction across the axis
  const Real s = std::sqrt(std::max<Real>(0, radius * radius - h * h)) / d2len;
  const Real spread = std::sqrt(2 * h * dh + dh * dh);
  for (const Real t : {tc - s, tc + s}) {
    const Real te = 2 * (3 * rel * Len(f) + spread + rel * radius) / d2len + kFloatRound * std::fabs(t) + 1e-300L;
    const V3 p = o + d * t - c3;
    const Real dp = dlen * te + kDirError * std::fabs(t) * dlen;
    const Real x = Dot(p, e0), y = Dot(p, e1), z = Dot(p, e2);
    Root& r = roots[n++];
    r.side = Combine(line, Interval(t, te, tnear, tfar));
    if (sphere) {
      const Real across = std::hypot(x, y);
      const Real u_error = across > 4 * dp ? 2 * dp / (2 * kPiL * across) + 2 * kFloatRound : kInfL;
      r.answer = {false, double(t), double(Turn(x, y)), double(std::atan2(across, z) / kPiL), double(te),
                  double(u_error), double(2 * dp / (kPiL * radius) + 2 * kFloatRound), true};
    } else {
      const Real height = z / length;
      const Real z_error = 2 * dp / length + kFloatRound;
      r.side = Combine(r.side, Within(height, z_error, 0, 1));
      r.answer = {false, double(t), double(Turn(x, y)), double(height), double(te),
                  double(2 * dp / (2 * kPiL * radius) + 2 * kFloatRound), double(z_error), true};
    }
  }
  Report(roots, n, &out);
  return out;
}

}  // namespace lanes
