// Mitsuba 3's smooth plastic: a diffuse base under a smooth dielectric coat of relative index
// η = ηint/ηext. The coat reflects F(θi) as a mirror (a delta lobe); the rest refracts in,
// scatters diffusely, bounces between base and coat, and what escapes is
//   f(wi, wo) = ρ/(1 − Fdr_int·[ρ]) · (1 − F(θi))(1 − F(θo)) / (π η²)
// with Fdr_int the diffuse reflectance of the coat's inside (FresnelDiffuseReflectance(1/η))
// and [ρ] = ρ when `nonlinear`, else 1 (Mitsuba 3's documented definition,
// src/bsdfs/plastic.cpp, after Weidlich & Wilkie 2007). Lobe choice: the specular lobe with
// probability ∝ F(θi)·w, the diffuse with ∝ (1 − F(θi))(1 − w), where w = s/(d + s) weighs
// the mean specular reflectance s against the mean diffuse reflectance d.
#include "render/materials/bsdf_lobes.h"

#include <algorithm>

#include "core/warp.h"
#include "render/materials/relative_fresnel.h"

namespace lanes::lobes {
namespace {

/// Mitsuba's scalar mean of a colour parameter (its channels' average).
float ChannelMean(const TextureParam& p) {
  const Vec3 m = p.Mean();
  return (m.x + m.y + m.z) / 3.0f;
}

/// The diffuse part's f·π/cos-free factor ρ/(1 − Fdr·[ρ]) · (1 − F_i)(1 − F_o)/η².
Vec3 DiffuseTerm(const Bsdf& b, float eta, float f_i, float f_o, const TexturePoint& at) {
  const Vec3 rho = b.diffuse_reflectance.Eval(at);
  const float fdr_int = FresnelDiffuseReflectance(1.0f / eta);
  const Vec3 denom = b.nonlinear ? Vec3(1.0f) - rho * fdr_int : Vec3(1.0f - fdr_int);
  const Vec3 base(rho.x / denom.x, rho.y / denom.y, rho.z / denom.z);
  return base * ((1.0f - f_i) * (1.0f - f_o) / (eta * eta));
}

}  // namespace

float PlasticSpecularProbability(const Bsdf& b, float coat_reflectance) {
  const float s = ChannelMean(b.specular_reflectance), d = ChannelMean(b.diffuse_reflectance);
  // A black surface (s = d = 0) has no preference; Mitsuba's ratio would be 0/0 there.
  const float w = s + d > 0 ? s / (s + d) : 0.5f;
  const float spec = coat_reflectance * w, diff = (1.0f - coat_reflectance) * (1.0f - w);
  return spec + diff > 0 ? spec / (spec + diff) : 0.0f;
}

Vec3 PlasticEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  if (!(wi.z > 0 && wo.z > 0)) return Vec3(0.0f);
  const float eta = b.int_ior / b.ext_ior;
  return DiffuseTerm(b, eta, FresnelRelativeR(wi.z, eta), FresnelRelativeR(wo.z, eta), at) * kInvPi;
}

float PlasticPdf(const Bsdf& b, Vec3 wi, Vec3 wo) {
  if (!(wi.z > 0 && wo.z > 0)) return 0.0f;
  const float f_i = FresnelRelativeR(wi.z, b.int_ior / b.ext_ior);
  return (1.0f - PlasticSpecularProbability(b, f_i)) * CosineHemispherePdf(wo);
}

bool PlasticSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out) {
  if (!(wi.z > 0)) return false;
  const float eta = b.int_ior / b.ext_ior;
  const float f_i = FresnelRelativeR(wi.z, eta);
  const float p_spec = PlasticSpecularProbability(b, f_i);
  if (u.x < p_spec) {
    out->wo = Vec3(-wi.x, -wi.y, wi.z);
    out->pdf = p_spec;
    out->weight = b.specular_reflectance.Eval(at) * (f_i / p_spec);
    out->delta = true;
    return true;
  }
  // The lobe choice used u.x below p_spec; what is left of it is uniform again.
  const Vec2 v(std::min((u.x - p_spec) / (1.0f - p_spec), kOneMinusEpsilon), u.y);
  out->wo = SquareToCosineHemisphere(v);
  if (!(out->wo.z > 0)) return false;
  const float p_diff = 1.0f - p_spec;
  out->pdf = p_diff * CosineHemispherePdf(out->wo);
  // f·cos/pdf: the cosine and 1/π cancel against the cosine-weighted density.
  out->weight = DiffuseTerm(b, eta, f_i, FresnelRelativeR(out->wo.z, eta), at) * (1.0f / p_diff);
  return true;
}

}  // namespace lanes::lobes
