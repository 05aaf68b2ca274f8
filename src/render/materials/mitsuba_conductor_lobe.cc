// Mitsuba 3's conductors (src/bsdfs/conductor.cpp, roughconductor.cpp): a smooth conductor
// (a delta reflection weighted by the complex Fresnel term) and the Walter et al. microfacet
// model over Mitsuba's MicrofacetDistribution with the separable Smith G. Both are one-sided:
// nothing is reflected for wi below the surface.
#include <cmath>

#include "render/materials/bsdf_lobes.h"
#include "render/materials/fresnel.h"

namespace lanes::lobes {
namespace {

/// Mitsuba's fresnel_conductor at incidence cosine c with the point's eta + i·k.
Vec3 ConductorFresnel(const Bsdf& b, float c, const TexturePoint& at) {
  return FresnelConductor(c, b.conductor_eta.Eval(at), b.conductor_k.Eval(at));
}

}  // namespace

Vec3 ConductorAlbedo(const Bsdf& b, const TexturePoint& at) {
  return ConductorFresnel(b, 1.0f, at) * b.specular_reflectance.Eval(at);
}

bool ConductorSample(const Bsdf& b, Vec3 wi, const TexturePoint& at, BsdfSample* out) {
  if (!(wi.z > 0)) return false;
  out->wo = Vec3(-wi.x, -wi.y, wi.z);
  out->pdf = 1.0f;
  out->delta = true;
  out->weight = b.specular_reflectance.Eval(at) * ConductorFresnel(b, wi.z, at);
  return true;
}

Vec3 MitsubaRoughConductorEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  if (!(wi.z > 0 && wo.z > 0)) return Vec3(0.0f);
  const Vec3 h = Normalize(wi + wo);
  const MicrofacetDistribution distr = b.MicrofacetAt(at);
  const float d = distr.D(h);
  if (d == 0.0f) return Vec3(0.0f);
  // Mitsuba returns f·cos θo = F·D·G/(4 cos θi); lanes' Eval is f alone.
  const float value = d * distr.G(wi, wo, h) / (4.0f * wi.z * wo.z);
  return ConductorFresnel(b, Dot(wi, h), at) * b.specular_reflectance.Eval(at) * value;
}

float MitsubaRoughConductorPdf(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  if (!(wi.z > 0 && wo.z > 0)) return 0.0f;
  const Vec3 m = Normalize(wi + wo);
  // The sidedness G1 enforces in Eval and Sample, repeated here as Mitsuba does.
  if (!(Dot(wi, m) > 0 && Dot(wo, m) > 0)) return 0.0f;
  const MicrofacetDistribution distr = b.MicrofacetAt(at);
  // The normal's density times the reflection Jacobian 1/(4 wo·m); with visible normals
  // wi·m = wo·m cancels against the density's |wi·m|.
  if (distr.sample_visible()) return distr.D(m) * distr.G1(wi, m) / (4.0f * wi.z);
  return distr.Pdf(wi, m) / (4.0f * Dot(wo, m));
}

bool MitsubaRoughConductorSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out) {
  if (!(wi.z > 0)) return false;
  const MicrofacetDistribution distr = b.MicrofacetAt(at);
  const MicrofacetSample s = distr.Sample(wi, u);
  out->wo = Reflect(wi, s.m);
  if (!(s.pdf != 0.0f && out->wo.z > 0)) return false;
  out->pdf = s.pdf / (4.0f * Dot(out->wo, s.m));
  if (!(out->pdf > 0)) return false;
  // f·cos θo/pdf, simplified as Mitsuba does: with visible normals D, G1(wi) and the cosines
  // cancel to G1(wo); otherwise G·(wi·m)/(cos θi cos θm).
  const float weight = distr.sample_visible() ? distr.G1(out->wo, s.m)
                                              : distr.G(wi, out->wo, s.m) * Dot(wi, s.m) / (wi.z * s.m.z);
  out->weight = ConductorFresnel(b, Dot(wi, s.m), at) * b.specular_reflectance.Eval(at) * weight;
  return true;
}

}  // namespace lanes::lobes
