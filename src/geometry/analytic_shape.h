#pragma once
// Exact analytic primitives beside the triangle meshes: Mitsuba 3's sphere, disk and cylinder.
// Each is a fixed shape in its object space placed by an object-to-world transform; the BVH
// bounds it, the kernels intersect it exactly (simd/shape_test.h), and the scene rebuilds its
// surface from the hit parameters the kernels store (SurfaceAt).

#include <cstdint>

#include "core/bbox.h"
#include "core/error.h"
#include "core/transform.h"
#include "core/vec.h"

namespace lanes {

/// The kinds, with the object-space shape each stands for (the same numbering as the kernels'
/// kShapeSphere, kShapeDisk, kShapeCylinder in simd/wide_bvh_layout.h).
enum class ShapeKind : uint32_t {
  kSphere = 0,    ///< the unit sphere about the origin
  kDisk = 1,      ///< the unit disk in the plane z = 0, facing +z
  kCylinder = 2,  ///< the open tube x^2 + y^2 = 1, 0 <= z <= 1 (no caps)
};

/// A surface point of an analytic shape.
struct ShapeSurface {
  Vec3 p;   ///< world position
  Vec3 n;   ///< unit normal, geometric and shading alike (flipped by flip_normals)
  Vec2 uv;  ///< Mitsuba 3's parameterisation (see AnalyticShape)
  /// dp/du and dp/dv of that parameterisation (Mitsuba's si.dp_du, si.dp_dv), world space.
  Vec3 dp_du{0.0f}, dp_dv{0.0f};
};

/// One analytic shape. Build it with Sphere(), Disk() or Cylinder(), which follow Mitsuba 3's
/// definitions and check them (lanes::Error, prefixed by `where` when it names a file).
///
/// uv, as Mitsuba 3 defines them from the object-space point (x, y, z), phi = atan2(y, x) in
/// [0, 2 pi): sphere (phi / 2 pi, theta / pi) with theta = acos(z); disk (r, phi / 2 pi) with
/// r = sqrt(x^2 + y^2); cylinder (phi / 2 pi, z).
///
/// Normals: the sphere's points away from its centre; the disk's is the transformed +z normal
/// (inverse transpose); the cylinder's is dp/du x dp/dv, outward for a right-handed to_world.
/// flip_normals turns them all around.
struct AnalyticShape {
  ShapeKind kind = ShapeKind::kSphere;
  /// Object to world, including what Mitsuba folds in: the sphere's centre and radius, the
  /// cylinder's p0, axis frame, radius and length.
  Transform to_world;
  bool flip_normals = false;

  /// Mitsuba's `sphere`: radius `radius` about `center`, then `to_world`, which must keep it a
  /// sphere (rotation, uniform scale, translation; Mitsuba 3 refuses others as well).
  static AnalyticShape Sphere(Vec3 center, float radius, const Transform& to_world = {},
                              bool flip_normals = false, const SourceLocation& where = {});
  /// Mitsuba's `disk`: the unit disk under `to_world` (any invertible affine map: an ellipse).
  static AnalyticShape Disk(const Transform& to_world = {}, bool flip_normals = false,
                            const SourceLocation& where = {});
  /// Mitsuba's `cylinder`: the open tube of `radius` from p0 to p1, then `to_world`, which
  /// must keep it a circular tube (no shear, equal scale across the axis).
  static AnalyticShape Cylinder(Vec3 p0, Vec3 p1, float radius, const Transform& to_world = {},
                                bool flip_normals = false, const SourceLocation& where = {});

  /// The world box, tight for rotated and scaled shapes, rounded outwards to float.
  BBox Bounds() const;
  /// World surface area (for area sampling and emitters).
  double SurfaceArea() const;
  /// The surface at the hit parameters the kernels store in HitBatch::u, v for this shape:
  /// the sphere's and cylinder's uv, the disk's object-space (x, y) (Mitsuba 3's choice for
  /// its disk). Computed in double from the exact parameterisation, so p lies on the surface.
  ShapeSurface SurfaceAt(float hit_u, float hit_v) const;
  /// A point chosen uniformly by area from u in [0, 1)^2 (density 1 / SurfaceArea(): the
  /// transforms each kind allows scale area by a constant), as SurfaceAt gives it.
  ShapeSurface SampleUniform(Vec2 u) const;
  /// The object-space point of parameters (hit_u, hit_v), in double.
  void ObjectPoint(float hit_u, float hit_v, double out[3]) const;
};

}  // namespace lanes
