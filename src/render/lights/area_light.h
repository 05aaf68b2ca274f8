#pragma once
// An emissive triangle mesh (Nori's AreaLight): constant radiance leaving the side its shading
// normal faces, sampled uniformly by area. Mitsuba 3's area emitter may give the radiance as a
// texture, looked up at the point's uv; it is still sampled uniformly by area, as Mitsuba does.

#include <optional>
#include <vector>

#include <memory>

#include "core/piecewise_constant_1d.h"
#include "core/vec.h"
#include "geometry/analytic_shape.h"
#include "render/lights/emitter.h"
#include "render/materials/texture.h"
#include "render/materials/texture_point.h"

namespace lanes {

/// One area emitter with its own copy of the mesh's triangles. Densities here are for this
/// light alone; LightSet folds in the selection probability.
class AreaLight {
 public:
  /// Copies mesh's triangles (and vertex normals when it has them). Throws Error at
  /// desc.location when the mesh has no area to emit from.
  AreaLight(const EmitterDesc& desc, const MeshSoA& mesh);
  /// The same for an analytic shape, sampled uniformly by area (AnalyticShape::SampleUniform).
  AreaLight(const EmitterDesc& desc, const AnalyticShape& shape);

  /// A point chosen uniformly by area, seen from ref_p: value = radiance toward ref_p / pdf,
  /// pdf in solid angle at ref_p. A zero sample when the point is seen edge-on or is ref_p.
  LightSample Sample(Vec3 ref_p, Vec2 u) const;
  /// The solid-angle density Sample gives p_light (unit shading normal n_light) from ref_p.
  float Pdf(Vec3 ref_p, Vec3 p_light, Vec3 n_light) const;
  /// Radiance toward to_viewer from a point with unit shading normal n, texture looked up at
  /// `at`: zero from the back.
  Vec3 Radiance(Vec3 n, Vec3 to_viewer, const TexturePoint& at = TexturePoint()) const {
    if (!(Dot(n, to_viewer) > 0.0f)) return Vec3(0.0f);
    return texture_ ? texture_->Eval(at) : radiance_;
  }
  /// A photon: a uniform point and a cosine-weighted direction about its normal, carrying
  /// L·π·A (the light's whole flux when L is constant, since each photon stands for all of it).
  PhotonSample SamplePhoton(Vec2 u_position, Vec2 u_direction) const;

  /// Total surface area of the mesh.
  double area() const { return area_; }

 private:
  struct SurfacePoint {
    Vec3 p, n;        // position and unit shading normal
    TexturePoint at;  // where a textured radiance is looked up (as Scene::Surface gives it)
  };
  SurfacePoint SamplePoint(Vec2 u) const;

  Vec3 radiance_;
  std::shared_ptr<const Texture> texture_;  // replaces radiance_ when set
  std::vector<Vec3> p0_, p1_, p2_;  // triangle corners
  std::vector<Vec3> n0_, n1_, n2_;  // corner normals; empty when the mesh has none
  std::vector<Vec2> uv0_, uv1_, uv2_;  // corner uvs; only for a textured light on a mesh with uvs
  PiecewiseConstant1D by_area_;     // triangle selection proportional to area
  double area_ = 0.0;
  std::optional<AnalyticShape> shape_;  // set for a shape's light (then no triangles)
};

}  // namespace lanes
