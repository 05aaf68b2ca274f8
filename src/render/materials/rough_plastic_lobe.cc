// Mitsuba 3's roughplastic: a diffuse base under a rough dielectric coat (Mitsuba 3's
// documented definition, src/bsdfs/roughplastic.cpp), with η = ηint/ηext and h the half vector:
//   f(wi, wo) = s F(wi·h) D(h) G(wi, wo, h) / (4 cos θi cos θo)
//             + ρ/(1 − R_int[ρ]) · T(θi) T(θo) / (π η²)
// where T is the coat's tabulated transmittance, R_int its internal diffuse reflectance
// (RoughPlasticTerms, computed once per BSDF) and [ρ] = ρ with `nonlinear`, else 1. Lobe
// choice: the glossy lobe with probability ∝ (1 − T(θi))·w, the diffuse with ∝ T(θi)(1 − w),
// w the specular sampling weight as in the smooth plastic.
#include "render/materials/bsdf_lobes.h"

#include <algorithm>

#include "core/error.h"
#include "core/warp.h"
#include "render/materials/relative_fresnel.h"
#include "render/materials/rough_plastic_terms.h"

namespace lanes::lobes {
namespace {

const RoughPlasticTerms& Terms(const Bsdf& b) {
  LANES_CHECK(b.rough_plastic != nullptr);  // set where the BSDF is made (PrepareRoughPlastic)
  return *b.rough_plastic;
}

}  // namespace

Vec3 RoughPlasticEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  if (!(wi.z > 0 && wo.z > 0)) return Vec3(0.0f);
  const RoughPlasticTerms& terms = Terms(b);
  const float eta = b.int_ior / b.ext_ior;
  const MicrofacetDistribution distr = b.MicrofacetAt(at);
  const Vec3 h = Normalize(wi + wo);
  const float f = FresnelRelativeR(Dot(wi, h), eta);
  const Vec3 glossy = b.specular_reflectance.Eval(at) * (f * distr.D(h) * distr.G(wi, wo, h) / (4.0f * wi.z * wo.z));
  const Vec3 rho = b.diffuse_reflectance.Eval(at);
  const float r_int = terms.internal_reflectance;
  const Vec3 denom = b.nonlinear ? Vec3(1.0f) - rho * r_int : Vec3(1.0f - r_int);
  const float t = terms.ExternalTransmittance(wi.z) * terms.ExternalTransmittance(wo.z) * kInvPi / (eta * eta);
  return glossy + Vec3(rho.x / denom.x, rho.y / denom.y, rho.z / denom.z) * t;
}

float RoughPlasticPdf(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  if (!(wi.z > 0 && wo.z > 0)) return 0.0f;
  const float p_glossy = PlasticSpecularProbability(b, 1.0f - Terms(b).ExternalTransmittance(wi.z));
  const MicrofacetDistribution distr = b.MicrofacetAt(at);
  const Vec3 h = Normalize(wi + wo);
  // The normal's density times the reflection Jacobian 1/(4 wo·h); for visible normals
  // D G1(wi) (wi·h)/cos θi over 4 wo·h, where wi·h = wo·h.
  const float glossy = distr.sample_visible() ? distr.D(h) * distr.G1(wi, h) / (4.0f * wi.z)
                                              : distr.Pdf(wi, h) / (4.0f * Dot(wo, h));
  return p_glossy * glossy + (1.0f - p_glossy) * CosineHemispherePdf(wo);
}

bool RoughPlasticSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out) {
  if (!(wi.z > 0)) return false;
  const float p_glossy = PlasticSpecularProbability(b, 1.0f - Terms(b).ExternalTransmittance(wi.z));
  if (u.x < p_glossy) {
    // What the lobe choice left of u.x is uniform again.
    const Vec2 v(std::min(u.x / p_glossy, kOneMinusEpsilon), u.y);
    const Vec3 m = b.MicrofacetAt(at).Sample(wi, v).m;
    out->wo = m * (2.0f * Dot(wi, m)) - wi;
  } else {
    const Vec2 v(std::min((u.x - p_glossy) / (1.0f - p_glossy), kOneMinusEpsilon), u.y);
    out->wo = SquareToCosineHemisphere(v);
  }
  if (!(out->wo.z > 0)) return false;
  out->pdf = RoughPlasticPdf(b, wi, out->wo, at);
  if (!(out->pdf > 0)) return false;
  // Both lobes can produce any direction, so the weight is the whole f·cos over the whole pdf.
  out->weight = RoughPlasticEval(b, wi, out->wo, at) * (out->wo.z / out->pdf);
  return IsFinite(out->weight);
}

}  // namespace lanes::lobes
