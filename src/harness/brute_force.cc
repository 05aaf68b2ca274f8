#include "harness/brute_force.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "harness/shape_reference.h"

namespace lanes {
namespace {

/// Float's unit in the last place at 1, and its smallest denormal.
constexpr double kFloatEps = 0x1.0p-23;
constexpr double kFloatTiny = 0x1.0p-149;
/// Magnitudes past which a float kernel's products may overflow, or below which its results
/// are denormal and lose their relative precision.
constexpr double kFloatHuge = double(std::numeric_limits<float>::max()) / 64.0;
constexpr double kFloatSmall = double(std::numeric_limits<float>::min()) * 64.0;

using Vec3d = std::array<double, 3>;

Vec3d Sub(const Vec3d& x, const Vec3d& y) { return {x[0] - y[0], x[1] - y[1], x[2] - y[2]}; }
Vec3d Cross(const Vec3d& x, const Vec3d& y) {
  return {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
}
double Dot(const Vec3d& x, const Vec3d& y) { return (x[0] * y[0] + x[1] * y[1]) + x[2] * y[2]; }
double MaxAbs(const Vec3d& x) { return std::max({std::fabs(x[0]), std::fabs(x[1]), std::fabs(x[2])}); }

/// A ray as the Ray contract defines it, in double: origin, direction and interval, or
/// invalid (it must miss everything).
struct RefRay {
  bool valid = false;
  Vec3d o, d;
  double tnear, tfar;
  double dmax;  ///< the largest |direction component|
};

RefRay ToRefRay(const Ray& ray) {
  RefRay r;
  const float d_in[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
  const float o_in[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
  // The contract: denormal direction components, and those below kNegligibleSlope of the
  // largest, count as zero.
  float d[3];
  for (int a = 0; a < 3; ++a) d[a] = std::fabs(d_in[a]) < std::numeric_limits<float>::min() ? 0.0f : d_in[a];
  const float largest = std::max({std::fabs(d[0]), std::fabs(d[1]), std::fabs(d[2])});
  for (float& c : d)
    if (std::fabs(c) < largest * kNegligibleSlope) c = 0.0f;
  if (!(ray.tfar >= ray.tnear)) return r;
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(o_in[a]) || !std::isfinite(d[a])) return r;
  if (largest == 0.0f || !std::isfinite(largest)) return r;
  r.valid = true;
  r.o = {o_in[0], o_in[1], o_in[2]};
  r.d = {d[0], d[1], d[2]};
  r.tnear = ray.tnear;
  r.tfar = ray.tfar;
  r.dmax = MaxAbs(r.d);
  return r;
}

/// One triangle against one ray.
struct TriangleAnswer {
  bool hit = false;      ///< what double precision decides
  bool certain = false;  ///< a float test decides the same, whichever way it rounds
  double t = 0, u = 0, v = 0, t_error = 0, uv_error = 0;
  bool only_edges_unresolved = false;
  bool edge_unresolved[3] = {false, false, false};  ///< the edge opposite each corner
};

/// The signed volumes E_a = d . (B x C), E_b = d . (C x A), E_c = d . (A x B) of the corners
/// seen from the origin (A = a - o, ...) weigh the corners: the ray meets the triangle where
/// all three have one sign (zeros count as either), at barycentrics E / (E_a + E_b + E_c).
/// Each E carries a bound on a float kernel's error on it. A float test projects the corners
/// along the ray onto a plane; each projected coordinate is within a few ulps of the corner's
/// distance from the origin (the rounding of p - o and of the projection), plus the denormal
/// spacing, and its magnitude is at most twice the corner's distance from the ray's line. The
/// edge function, a 2x2 determinant of two projected corners, errs by each coordinate's
/// error times the other's magnitude, plus its own rounding; E is that determinant times
/// the dominant direction component. The bounds carry a factor of 4 of margin.
TriangleAnswer TestTriangle(const RefRay& r, const Vec3d corner[3]) {
  TriangleAnswer ans;
  const Vec3d rel[3] = {Sub(corner[0], r.o), Sub(corner[1], r.o), Sub(corner[2], r.o)};
  const double e[3] = {Dot(r.d, Cross(rel[1], rel[2])), Dot(r.d, Cross(rel[2], rel[0])),
                       Dot(r.d, Cross(rel[0], rel[1]))};
  double dist[3], coord_error[3], coord_size[3];
  auto volume_errors = [&](double* e_error) {
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      e_error[i] = 4.0 * r.dmax *
                   (coord_size[j] * coord_error[k] + coord_size[k] * coord_error[j] + coord_error[j] * coord_error[k] +
                    2.0 * kFloatEps * coord_size[j] * coord_size[k] + 2.0 * kFloatTiny);
    }
  };
  // First with a corner's distance from the ray's line bounded by (1 + sqrt 3) times its
  // distance from the origin: most triangles are certainly missed on that bound already.
  for (int i = 0; i < 3; ++i) {
    dist[i] = MaxAbs(rel[i]);
    coord_error[i] = 2.0 * kFloatEps * dist[i] + 2.0 * kFloatTiny;
    coord_size[i] = 6.0 * dist[i] + coord_error[i];
  }
  double e_error[3];
  volume_errors(e_error);
  const bool loose_negative = e[0] < -e_error[0] || e[1] < -e_error[1] || e[2] < -e_error[2];
  const bool loose_positive = e[0] > e_error[0] || e[1] > e_error[1] || e[2] > e_error[2];
  if (loose_negative && loose_positive) return ans;  // certainly outside
  const double dd = Dot(r.d, r.d);
  double along[3], off_line[3];
  for (int i = 0; i < 3; ++i) {
    along[i] = Dot(rel[i], r.d) / dd;
    off_line[i] = MaxAbs({rel[i][0] - along[i] * r.d[0], rel[i][1] - along[i] * r.d[1], rel[i][2] - along[i] * r.d[2]});
    coord_size[i] = 2.0 * off_line[i] + coord_error[i];
  }
  volume_errors(e_error);
  bool out_of_range = false;
  for (int i = 0; i < 3; ++i)
    out_of_range = out_of_range || dist[i] > kFloatHuge || 8.0 * dist[(i + 1) % 3] * dist[(i + 2) % 3] > kFloatHuge;
  const double sum = e[0] + e[1] + e[2];
  const double sum_error = e_error[0] + e_error[1] + e_error[2];
  const bool some_negative = e[0] < 0 || e[1] < 0 || e[2] < 0;
  const bool some_positive = e[0] > 0 || e[1] > 0 || e[2] > 0;
  const bool inside = !(some_negative && some_positive) && sum != 0;
  // Outside for certain: two volumes of opposite sign, both past their bounds.
  bool surely_negative = false, surely_positive = false, unresolved_edge = false;
  for (int i = 0; i < 3; ++i) {
    surely_negative = surely_negative || e[i] < -e_error[i];
    surely_positive = surely_positive || e[i] > e_error[i];
    unresolved_edge = unresolved_edge || std::fabs(e[i]) <= e_error[i];
  }
  if (surely_negative && surely_positive) return ans;  // certainly outside
  if (sum == 0) {
    // In the triangle's plane, or a degenerate triangle: a float test's rounding alone can
    // make it a hit, and there is no t to compare with (NaN).
    ans.t = std::numeric_limits<double>::quiet_NaN();
    return ans;
  }
  // Nearly so, within rounding: double precision still decides, but a float test may answer
  // anything.
  const bool unresolved_plane = std::fabs(sum) <= sum_error;
  ans.u = e[1] / sum;
  ans.v = e[2] / sum;
  const double w = e[0] / sum;
  ans.t = (w * Dot(rel[0], r.d) + ans.u * Dot(rel[1], r.d) + ans.v * Dot(rel[2], r.d)) / dd;
  // A float test's t is the corners' distances along the ray averaged with its weights, so
  // an error in a weight moves t by that error times the corner's distance from the hit
  // along the ray; the rest is the rounding of the average.
  const double weights[3] = {w, ans.u, ans.v};
  double weight_spread = 0, weighted_size = 0, abs_sum = 0;
  for (int i = 0; i < 3; ++i) {
    const double spread = std::fabs(along[i] - ans.t) + off_line[i] / r.dmax;
    weight_spread += (e_error[i] + std::fabs(weights[i]) * sum_error) * spread;
    weighted_size += std::fabs(e[i]) * dist[i];
    abs_sum += std::fabs(e[i]);
  }
  // Where the average's products underflow, their denormal spacing bounds its error instead.
  ans.t_error = 2.0 * (weight_spread / std::fabs(sum) + 8.0 * kFloatEps * std::fabs(ans.t) * abs_sum / std::fabs(sum) +
                       8.0 * kFloatTiny * r.dmax / std::fabs(sum)) +
                kFloatSmall;
  ans.uv_error = 2.0 * (std::max({e_error[0], e_error[1], e_error[2]}) +
                        std::max({std::fabs(ans.u), std::fabs(ans.v), 1.0}) * sum_error) /
                     std::fabs(sum) +
                 8.0 * kFloatEps;
  ans.hit = inside && std::isfinite(ans.t) && ans.t >= r.tnear && ans.t <= r.tfar;
  const bool surely_in_interval = ans.t - ans.t_error > r.tnear && ans.t + ans.t_error < r.tfar;
  const bool surely_out_of_interval = ans.t + ans.t_error < r.tnear || ans.t - ans.t_error > r.tfar;
  // The float kernel's determinant (the sum over the dominant direction component) or its t
  // underflowing into denormals, or its products overflowing, loses a hit it should find.
  out_of_range = out_of_range || std::fabs(sum) / r.dmax < kFloatSmall ||
                 weighted_size / (r.dmax * r.dmax) > kFloatHuge || std::fabs(ans.t) < kFloatSmall;
  if (unresolved_plane) {
    ans.t_error = ans.uv_error = std::numeric_limits<double>::infinity();
    ans.hit = inside && std::isfinite(ans.t) && ans.t >= r.tnear && ans.t <= r.tfar;
    return ans;
  }
  if (surely_out_of_interval) {
    ans.hit = false;
    ans.certain = true;
    return ans;
  }
  ans.certain = !unresolved_edge && surely_in_interval && !out_of_range;
  // Within rounding of an edge and nowhere else: the edge's neighbour, if the mesh has one,
  // takes the hit a float test may deny this triangle (BruteForceJudge looks).
  ans.only_edges_unresolved = unresolved_edge && surely_in_interval && !out_of_range;
  for (int i = 0; i < 3; ++i) ans.edge_unresolved[i] = std::fabs(e[i]) <= e_error[i];
  return ans;
}

/// Calls visit(global_prim, answer, corners) for every triangle that is hit or may be hit.
template <typename Visit>
void ForEachCandidate(std::span<const MeshSoA* const> meshes, const Ray& ray, Visit&& visit) {
  const RefRay r = ToRefRay(ray);
  if (!r.valid) return;
  uint32_t base = 0;
  for (const MeshSoA* mesh : meshes) {
    const uint32_t n = uint32_t(mesh->TriangleCount());
    for (uint32_t i = 0; i < n; ++i) {
      Vec3d corner[3];
      bool finite = true;
      const uint32_t index[3] = {mesh->i0[i], mesh->i1[i], mesh->i2[i]};
      for (int k = 0; k < 3; ++k) {
        const uint32_t c = index[k];
        corner[k] = {mesh->px[c], mesh->py[c], mesh->pz[c]};
        finite = finite && std::isfinite(corner[k][0]) && std::isfinite(corner[k][1]) && std::isfinite(corner[k][2]);
      }
      if (!finite) continue;  // the kernels' non-finite results never hit
      const TriangleAnswer a = TestTriangle(r, corner);
      if (a.hit || !a.certain) visit(base + i, a, corner);
    }
    base += n;
  }
}

TriangleHit ToHit(uint32_t prim, const TriangleAnswer& a) { return {float(a.t), float(a.u), float(a.v), prim}; }

}  // namespace

RayVerdict BruteForceJudge(std::span<const MeshSoA* const> meshes, const Ray& ray) {
  return BruteForceJudge(meshes, {}, ray);
}

RayVerdict BruteForceJudge(std::span<const MeshSoA* const> meshes,
                           std::span<const AnalyticShape> shapes, const Ray& ray) {
  RayVerdict verdict;
  double best_t = std::numeric_limits<double>::infinity();
  struct EdgeCase {
    size_t candidate;
    TriangleAnswer answer;
    Vec3d corner[3];
  };
  std::vector<EdgeCase> edge_cases;
  ForEachCandidate(meshes, ray, [&](uint32_t prim, const TriangleAnswer& a, const Vec3d* corner) {
    if (a.only_edges_unresolved) edge_cases.push_back({verdict.candidates_.size(), a, {corner[0], corner[1], corner[2]}});
    verdict.candidates_.push_back({prim, a.hit && a.certain, a.t, a.u, a.v, a.t_error, a.uv_error});
    if (a.hit && (a.t < best_t || (a.t == best_t && prim < verdict.closest_.prim))) {
      best_t = a.t;
      verdict.closest_ = ToHit(prim, a);
    }
  });
  // Watertightness: a ray within rounding of edges, each shared with another triangle it may
  // meet there, meets one of them for certain, though rounding decides which. The triangle
  // double precision says is hit stands for that surface: a miss, or a hit certainly behind
  // it, is wrong; its neighbours at the same t stay right answers. A neighbour closes an edge
  // only if, seen along the ray, it lies on the edge's other side: a coincident duplicate or
  // a fold seen edge-on leaves a gap the ray may pass through.
  const Vec3d d = {double(ray.direction.x), double(ray.direction.y), double(ray.direction.z)};
  auto side = [&](const Vec3d& p, const Vec3d& q, const Vec3d& r) { return Dot(Cross(Sub(q, p), Sub(r, p)), d); };
  auto opposite_corner = [](const EdgeCase& x, const Vec3d& p, const Vec3d& q) -> const Vec3d* {
    for (int i = 0; i < 3; ++i) {
      const Vec3d& a = x.corner[(i + 1) % 3];
      const Vec3d& b = x.corner[(i + 2) % 3];
      if ((a == p && b == q) || (a == q && b == p)) return &x.corner[i];
    }
    return nullptr;
  };
  for (const EdgeCase& x : edge_cases) {
    if (!x.answer.hit) continue;
    bool closed = true;
    for (int i = 0; i < 3 && closed; ++i) {
      if (!x.answer.edge_unresolved[i]) continue;
      const Vec3d& p = x.corner[(i + 1) % 3];
      const Vec3d& q = x.corner[(i + 2) % 3];
      const double own_side = side(p, q, x.corner[i]);
      closed = std::any_of(edge_cases.begin(), edge_cases.end(), [&](const EdgeCase& y) {
        const Vec3d* other = &y != &x ? opposite_corner(y, p, q) : nullptr;
        return other != nullptr && own_side * side(p, q, *other) < 0.0 &&
               std::fabs(y.answer.t - x.answer.t) <= y.answer.t_error + x.answer.t_error;
      });
    }
    if (closed) verdict.candidates_[x.candidate].certain = true;
  }
  // The shapes, after every triangle; the reference's own answer is a shape's first root
  // that is certainly hit, else its first that may be.
  const RefRay r = ToRefRay(ray);
  uint32_t prim = 0;
  for (const MeshSoA* mesh : meshes) prim += uint32_t(mesh->TriangleCount());
  for (size_t k = 0; k < shapes.size() && r.valid; ++k, ++prim) {
    const std::vector<ShapeRootAnswer> roots = ReferenceShapeRoots(shapes[k], r.o.data(), r.d.data(), r.tnear, r.tfar);
    const ShapeRootAnswer* own = nullptr;
    for (const ShapeRootAnswer& a : roots) {
      verdict.shape_candidates_.push_back({{prim, a.certain, a.t, a.u, a.v, a.t_error, a.v_error}, a.u_error, a.periodic_u});
      if (!own || (a.certain && !own->certain)) own = &a;
    }
    if (own && (own->t < best_t || (own->t == best_t && prim < verdict.closest_.prim))) {
      best_t = own->t;
      verdict.closest_ = {float(own->t), float(own->u), float(own->v), prim};
    }
  }
  return verdict;
}

bool RayVerdict::AnyCertain() const {
  return std::any_of(candidates_.begin(), candidates_.end(), [](const Candidate& c) { return c.certain; }) ||
         std::any_of(shape_candidates_.begin(), shape_candidates_.end(),
                     [](const ShapeCandidate& s) { return s.c.certain; });
}

bool RayVerdict::Matches(const TriangleHit& got, const Candidate& c, double u_error, bool periodic_u) const {
  if (c.prim != got.prim) return false;
  // A candidate in its plane (NaN t) has no value to compare: rounding alone made it a hit.
  const bool in_plane = std::isnan(c.t);
  double du = std::fabs(got.u - c.u);
  if (periodic_u) du = std::min(du, 1.0 - du);
  if (in_plane ? !std::isfinite(got.t)
               : !(std::fabs(got.t - c.t) <= c.t_error && du <= u_error && std::fabs(got.v - c.v) <= c.uv_error))
    return false;
  const double lowest = in_plane ? double(got.t) : c.t - c.t_error;
  const auto nearer = [&](const Candidate& q) { return q.certain && q.t + q.t_error < lowest; };
  return std::none_of(candidates_.begin(), candidates_.end(), nearer) &&
         std::none_of(shape_candidates_.begin(), shape_candidates_.end(),
                      [&](const ShapeCandidate& s) { return nearer(s.c); });
}

bool RayVerdict::AcceptsClosest(const TriangleHit& got) const {
  if (!got.Hit()) return !AnyCertain();
  // Any candidate of the prim the hit matches (a shape may have two roots to choose from).
  return std::any_of(candidates_.begin(), candidates_.end(),
                     [&](const Candidate& c) { return Matches(got, c, c.uv_error, false); }) ||
         std::any_of(shape_candidates_.begin(), shape_candidates_.end(),
                     [&](const ShapeCandidate& s) { return Matches(got, s.c, s.u_error, s.periodic_u); });
}

bool RayVerdict::AcceptsOccluded(bool occluded) const {
  if (occluded) return !candidates_.empty() || !shape_candidates_.empty();
  return !AnyCertain();
}

TriangleHit BruteForceClosest(std::span<const MeshSoA* const> meshes, const Ray& ray) {
  return BruteForceJudge(meshes, ray).closest();
}

bool BruteForceAny(std::span<const MeshSoA* const> meshes, const Ray& ray) {
  return BruteForceClosest(meshes, ray).Hit();
}

void BruteForceIntersect(std::span<const MeshSoA* const> meshes, const RayBatch& rays,
                         HitBatch* hits) {
  hits->Resize(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) {
    const TriangleHit h = BruteForceClosest(meshes, rays.Get(i));
    hits->t[i] = h.t;
    hits->u[i] = h.u;
    hits->v[i] = h.v;
    hits->prim[i] = h.prim;
  }
}

void BruteForceOccluded(std::span<const MeshSoA* const> meshes, const RayBatch& rays,
                        std::vector<uint8_t>* occluded) {
  occluded->resize(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) {
    (*occluded)[i] = BruteForceAny(meshes, rays.Get(i)) ? 1 : 0;
  }
}

}  // namespace lanes
