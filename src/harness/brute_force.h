#pragma once
// The reference every accelerator is checked against: each ray against every triangle, written
// apart from the kernels it checks. It shares neither their ray set-up (simd/prepared_ray.h)
// nor their triangle test: each triangle is tested in double precision by signed volumes
// (scalar triple products of the ray direction and the corners seen from the origin: the
// permuted inner products of Plücker coordinates, Shoemake 1998, "Plücker coordinate
// tutorial", Ray Tracing News 11(1)), a formulation without the kernels' shear or dominant
// axis (Woop, Benthin, Wald 2013), so a bug in that set-up cannot pass unseen. It stays watertight: a shared edge's volume is the same products negated, whatever
// the precision, so a ray through a shared edge or vertex meets one of its triangles.
//
// A float kernel and this reference may legitimately decide differently where the ray meets a
// triangle within float rounding of an edge, of tnear or tfar, or where the float test leaves
// its range (products that overflow, or underflow into denormals). BruteForceJudge() says
// where: each triangle's answer carries the float test's error bound, and within it either
// answer is right ("undecidable"), as fuzz/reference_check.cc has always allowed. A ray
// within rounding of edges that each have a neighbour there must still hit one of them.

#include <cstdint>
#include <span>
#include <vector>

#include "accel/bvh_traversal.h"
#include "core/ray_batch.h"
#include "geometry/analytic_shape.h"
#include "geometry/mesh_soa.h"

namespace lanes {

/// Closest hit of `ray` in [tnear, tfar] over all triangles of `meshes` (global prim = mesh
/// offset + local index) as double precision decides it, t, u, v rounded to float; among hits
/// at exactly equal t the lowest prim wins.
TriangleHit BruteForceClosest(std::span<const MeshSoA* const> meshes, const Ray& ray);
/// Whether `ray` hits any triangle in [tnear, tfar] (BruteForceClosest(...).Hit()).
bool BruteForceAny(std::span<const MeshSoA* const> meshes, const Ray& ray);

/// Batch forms with the Accel::Intersect / Accel::Occluded contracts (serial).
void BruteForceIntersect(std::span<const MeshSoA* const> meshes, const RayBatch& rays,
                         HitBatch* hits);
void BruteForceOccluded(std::span<const MeshSoA* const> meshes, const RayBatch& rays,
                        std::vector<uint8_t>* occluded);

/// Which answers a float kernel may give for one ray: every triangle the ray may meet, each
/// with its double-precision t, u, v and the float test's error bound on them.
class RayVerdict {
 public:
  /// The reference's own answer (as BruteForceClosest).
  const TriangleHit& closest() const { return closest_; }
  /// Whether `got` is a right closest hit: a miss where no triangle is certainly hit, or a
  /// triangle the ray may meet, at its t, u, v within the bound, with none certainly nearer.
  bool AcceptsClosest(const TriangleHit& got) const;
  /// Whether `occluded` is a right any-hit answer: true needs a triangle the ray may meet,
  /// false needs none certainly met.
  bool AcceptsOccluded(bool occluded) const;

 private:
  friend RayVerdict BruteForceJudge(std::span<const MeshSoA* const> meshes,
                                    std::span<const AnalyticShape> shapes, const Ray& ray);
  struct Candidate {
    uint32_t prim;
    bool certain;  ///< hit whichever way float rounding goes
    double t, u, v, t_error, uv_error;
  };
  /// A shape's root a kernel may report (a shape may have two, near a boundary). Kept apart
  /// from the triangles' candidates, which a ray in the plane of a huge mesh has millions of.
  struct ShapeCandidate {
    Candidate c;      ///< uv_error bounds v
    double u_error;   ///< the bound on u
    bool periodic_u;  ///< u is a turn: 0 and 1 meet
  };
  /// Whether `got` matches candidate c (u within u_error, periodic or not) with no certain
  /// hit of either list nearer than it may be.
  bool Matches(const TriangleHit& got, const Candidate& c, double u_error, bool periodic_u) const;
  bool AnyCertain() const;
  std::vector<Candidate> candidates_;
  std::vector<ShapeCandidate> shape_candidates_;
  TriangleHit closest_;
};

/// Tests `ray` against every triangle of `meshes` and keeps what RayVerdict needs.
RayVerdict BruteForceJudge(std::span<const MeshSoA* const> meshes, const Ray& ray);
/// The same over triangles and analytic shapes (global ids: the triangles, then shape k at
/// the triangle count + k), the shapes tested in long double (harness/shape_reference.h).
RayVerdict BruteForceJudge(std::span<const MeshSoA* const> meshes,
                           std::span<const AnalyticShape> shapes, const Ray& ray);

}  // namespace lanes
