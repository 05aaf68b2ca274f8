#pragma once
// Helpers for the emitter tests: meshes built in memory, and a mean-versus-exact check with a
// bound from the sample's own standard error (a z-test; the sample sizes are large).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <vector>

#include "core/bbox.h"
#include "harness/statistics.h"
#include "core/vec.h"
#include "geometry/mesh_soa.h"

namespace lanes::testing {

/// A mesh from corner positions and triangles (and optional per-vertex normals).
/// The box [−1, 1]³, for lights that need scene bounds.
inline BBox UnitBounds() {
  BBox b;
  b.Extend(Vec3(-1.0f));
  b.Extend(Vec3(1.0f));
  return b;
}

inline MeshSoA MakeMesh(std::initializer_list<Vec3> vertices, std::initializer_list<std::array<uint32_t, 3>> triangles,
                        std::vector<Vec3> normals = {}) {
  MeshSoA m;
  m.name = "test-mesh";
  for (Vec3 v : vertices) m.px.push_back(v.x), m.py.push_back(v.y), m.pz.push_back(v.z);
  for (const auto& t : triangles) m.i0.push_back(t[0]), m.i1.push_back(t[1]), m.i2.push_back(t[2]);
  for (Vec3 n : normals) m.nx.push_back(n.x), m.ny.push_back(n.y), m.nz.push_back(n.z);
  for (uint32_t i = 0; i < m.TriangleCount(); ++i) m.source_triangle.push_back(i);
  return m;
}

/// The square [x0, x1] × [y0, y1] at height z, wound so that its geometric normal is −z
/// (facing a receiver below it).
inline MeshSoA DownFacingSquare(float x0, float x1, float y0, float y1, float z) {
  return MakeMesh({{x0, y0, z}, {x0, y1, z}, {x1, y1, z}, {x1, y0, z}}, {{0, 1, 2}, {0, 2, 3}});
}

/// Passes when the sample mean is within `sigmas` standard errors (plus a relative slack for
/// float rounding) of the exact value; a wrong estimator fails by many standard errors.
inline ::testing::AssertionResult MeanMatches(const RunningStats& s, double exact, double sigmas = 4.0) {
  const double stderr_mean = std::sqrt(s.Variance() / double(s.count));
  const double bound = sigmas * stderr_mean + 1e-5 * std::fabs(exact) + 1e-12;
  if (std::fabs(s.mean - exact) <= bound) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "mean " << s.mean << " vs exact " << exact << " (standard error "
                                       << stderr_mean << ", " << s.count << " samples)";
}

/// Irradiance at a point with unit normal n from a polygon of constant radiance L (vertices in
/// order, all above the point's horizon): Lambert's formula E = L/2 · Σ Θ_i (n · Γ_i), Θ_i the
/// angle subtended by edge i and Γ_i the unit normal of the plane through x and that edge
/// (Arvo, "Applications of Irradiance Tensors to the Simulation of Non-Lambertian Phenomena", 1995).
inline double PolygonIrradiance(const std::vector<Vec3>& polygon, Vec3 x, Vec3 n, double radiance) {
  double sum = 0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vec3 a = Normalize(polygon[i] - x), b = Normalize(polygon[(i + 1) % polygon.size()] - x);
    const double angle = std::acos(std::clamp(double(Dot(a, b)), -1.0, 1.0));
    sum += angle * double(Dot(n, Normalize(Cross(a, b))));
  }
  return 0.5 * radiance * std::fabs(sum);
}

}  // namespace lanes::testing
