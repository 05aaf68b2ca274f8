#include "render/lights/area_light.h"

#include <cmath>
#include <limits>

#include "core/frame.h"
#include "core/warp.h"
#include "geometry/mesh_soa.h"

namespace lanes {
namespace {

/// Below this |cos θ| at the light a point is seen edge-on: its solid-angle density would be
/// infinite (or nearly) and its contribution zero, so it is returned as a zero sample.
constexpr float kMinLightCosine = 1e-7f;

}  // namespace

AreaLight::AreaLight(const EmitterDesc& desc, const MeshSoA& mesh) : radiance_(desc.radiance), texture_(desc.texture) {
  const size_t n = mesh.TriangleCount();
  const bool normals = mesh.HasNormals();
  const bool uvs = texture_ && mesh.HasUvs();
  std::vector<float> areas;
  areas.reserve(n);
  for (size_t t = 0; t < n; ++t) {
    const uint32_t i0 = mesh.i0[t], i1 = mesh.i1[t], i2 = mesh.i2[t];
    const Vec3 a = mesh.Position(i0), b = mesh.Position(i1), c = mesh.Position(i2);
    p0_.push_back(a);
    p1_.push_back(b);
    p2_.push_back(c);
    if (normals) {
      n0_.push_back(mesh.Normal(i0));
      n1_.push_back(mesh.Normal(i1));
      n2_.push_back(mesh.Normal(i2));
    }
    if (uvs) {
      uv0_.emplace_back(mesh.u[i0], mesh.v[i0]);
      uv1_.emplace_back(mesh.u[i1], mesh.v[i1]);
      uv2_.emplace_back(mesh.u[i2], mesh.v[i2]);
    }
    const float triangle_area = 0.5f * Length(Cross(b - a, c - a));
    areas.push_back(std::isfinite(triangle_area) ? triangle_area : 0.0f);
    area_ += areas.back();
  }
  if (!(area_ > 0.0) || !std::isfinite(area_))
    throw Error(desc.location, "area emitter on mesh '" + mesh.name + "', which has no surface area");
  by_area_ = PiecewiseConstant1D(std::move(areas));
}

AreaLight::AreaLight(const EmitterDesc& desc, const AnalyticShape& shape)
    : radiance_(desc.radiance), texture_(desc.texture), area_(shape.SurfaceArea()), shape_(shape) {
  if (!(area_ > 0.0) || !std::isfinite(area_))
    throw Error(desc.location, "area emitter on a shape with no surface area");
}

AreaLight::SurfacePoint AreaLight::SamplePoint(Vec2 u) const {
  if (shape_) {
    const ShapeSurface s = shape_->SampleUniform(u);
    // The v flip Scene::Surface makes for shapes (Mitsuba's v runs down an image).
    return {s.p, s.n, TexturePoint(Vec2(s.uv.x, 1.0f - s.uv.y))};
  }
  float u_reused = 0.0f;
  const uint32_t t = by_area_.SampleDiscrete(u.x, nullptr, &u_reused);
  // Uniform barycentrics by the square-root map (Shirley, "Monte Carlo Techniques for Direct
  // Lighting Calculations", 1996; PBRT 3rd ed., section 13.6.5).
  const float su = std::sqrt(u_reused);
  const float b0 = 1.0f - su, b1 = u.y * su, b2 = 1.0f - b0 - b1;
  SurfacePoint s;
  s.p = p0_[t] * b0 + p1_[t] * b1 + p2_[t] * b2;
  const Vec3 ng = Normalize(Cross(p1_[t] - p0_[t], p2_[t] - p0_[t]));
  s.n = ng;
  if (!n0_.empty()) {
    // The same interpolation as Scene::Surface, so a ray that hits this point finds this normal.
    const Vec3 ns = n0_[t] * b0 + n1_[t] * b1 + n2_[t] * b2;
    const float len = Length(ns);
    if (len > 0.0f) s.n = ns / len;
  }
  s.at = TexturePoint(Vec2(0.0f, 0.0f), t, Vec2(b1, b2));
  // Interpolated as Scene::Surface does, so a hit at this point looks up the same texel.
  if (!uv0_.empty()) s.at.uv = uv0_[t] * b0 + uv1_[t] * b1 + uv2_[t] * b2;
  return s;
}

LightSample AreaLight::Sample(Vec3 ref_p, Vec2 u) const {
  const SurfacePoint s = SamplePoint(u);
  LightSample out;
  const Vec3 d = s.p - ref_p;
  const float dist2 = Dot(d, d);
  out.distance = std::sqrt(dist2);
  out.wi = out.distance > 0.0f ? d / out.distance : Vec3(0.0f, 0.0f, 1.0f);
  const float cos_light = Dot(s.n, out.wi);
  if (!(dist2 > 0.0f) || !(std::fabs(cos_light) > kMinLightCosine)) return out;
  // Area density 1/A converted to solid angle: dA = d² dω / |cos θ_light| (PBRT 3rd ed., 5.5.3).
  out.pdf = float(double(dist2) / (area_ * std::fabs(cos_light)));
  if (!std::isfinite(out.pdf)) {
    out.pdf = 0.0f;
    return out;
  }
  // wi runs from ref_p to the light, so the light faces ref_p when cos_light < 0.
  out.value = Radiance(s.n, -out.wi, s.at) / out.pdf;
  return out;
}

float AreaLight::Pdf(Vec3 ref_p, Vec3 p_light, Vec3 n_light) const {
  const Vec3 d = p_light - ref_p;
  const float dist2 = Dot(d, d);
  if (!(dist2 > 0.0f)) return 0.0f;
  const float cos_light = Dot(n_light, d) / std::sqrt(dist2);
  if (!(std::fabs(cos_light) > kMinLightCosine)) return 0.0f;
  const float pdf = float(double(dist2) / (area_ * std::fabs(cos_light)));
  return std::isfinite(pdf) ? pdf : 0.0f;
}

PhotonSample AreaLight::SamplePhoton(Vec2 u_position, Vec2 u_direction) const {
  const SurfacePoint s = SamplePoint(u_position);
  PhotonSample out;
  out.origin = s.p;
  out.direction = Frame(s.n).ToWorld(SquareToCosineHemisphere(u_direction));
  // Le·cos θ / (pdf_A · pdf_ω) with pdf_A = 1/A and pdf_ω = cos θ/π.
  out.power = (texture_ ? texture_->Eval(s.at) : radiance_) * float(kPi * area_);
  return out;
}

}  // namespace lanes
