// Mitsuba 3's roughdielectric: Walter, Marschner, Li and Torrance, "Microfacet Models for
// Refraction through Rough Surfaces" (EGSR 2007) over Mitsuba's MicrofacetDistribution, as
// Mitsuba 3 defines it (src/bsdfs/roughdielectric.cpp), in radiance mode. With η = ηo/ηi the
// relative index across the interface (η_int/η_ext = `eta` from outside, its inverse from
// inside) and m the generalised half vector (wi + η wo normalised, turned to the normal's side):
//   reflection    f = F D G / (4 |cos θi| |cos θo|)
//   transmission  f = (1 − F) D G |wi·m| |wo·m| / (|cos θi| |cos θo| (wi·m + η wo·m)²)
// Walter's transmission term carries a factor η²; radiance mode scales it by 1/η² (radiance
// is compressed into the denser medium's smaller solid angle), which cancels it. So
// f(wi, wo)/ηi² = f(wo, wi)/ηo², where ηi, ηo are the indices on wi's and wo's sides.
// Sampling: a microfacet normal from the distribution (visible normals, or D cos θ with
// Walter's roughness widening 1.2 − 0.2 √|cos θi|), then reflection with probability F(wi·m).
#include "render/materials/bsdf_lobes.h"

#include <cmath>
#include <cstring>

#include "core/rng.h"
#include "render/materials/relative_fresnel.h"

namespace lanes::lobes {
namespace {

float SignOf(float x) { return x < 0 ? -1.0f : 1.0f; }

/// The distribution Sample and Pdf draw normals from: Mitsuba widens it by Walter's factor
/// when it samples all normals rather than the visible ones.
MicrofacetDistribution SamplingDistribution(const MicrofacetDistribution& d, float cos_theta_i) {
  if (d.sample_visible()) return d;
  const float s = 1.2f - 0.2f * std::sqrt(std::fabs(cos_theta_i));
  return MicrofacetDistribution(d.type(), d.alpha_u() * s, d.alpha_v() * s, false);
}

/// The generalised half vector of (wi, wo) on the normal's side, and whether it is a reflection.
Vec3 HalfVector(Vec3 wi, Vec3 wo, float eta, bool reflect) {
  const Vec3 m = Normalize(wi + wo * (reflect ? 1.0f : eta));
  return m * SignOf(m.z);
}

/// A third uniform number for the reflect/refract choice. Mitsuba draws it separately from the
/// two that pick the normal; lanes' Sample gets two, so it is hashed from both (SplitMix64 of
/// their bits: for any pattern of (u.x, u.y), the choice is as good as independent of the normal).
float LobeNumber(Vec2 u) {
  uint32_t x, y;
  std::memcpy(&x, &u.x, 4);
  std::memcpy(&y, &u.y, 4);
  return float(MixBits((uint64_t(x) << 32) | y) >> 40) * 0x1.0p-24f;
}

}  // namespace

Vec3 RoughDielectricEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  const float cos_i = wi.z, cos_o = wo.z;
  if (cos_i == 0 || cos_o == 0) return Vec3(0.0f);  // perfectly grazing: nothing (as Mitsuba)
  const float eta_int = b.int_ior / b.ext_ior;
  const bool reflect = cos_i * cos_o > 0;
  const float eta = cos_i > 0 ? eta_int : 1.0f / eta_int;
  const Vec3 m = HalfVector(wi, wo, eta, reflect);
  const MicrofacetDistribution distr = b.MicrofacetAt(at);
  const float d = distr.D(m), g = distr.G(wi, wo, m);
  const float f = FresnelRelativeR(Dot(wi, m), eta_int);
  if (reflect) return b.specular_reflectance.Eval(at) * (f * d * g / (4.0f * std::fabs(cos_i) * std::fabs(cos_o)));
  const float wi_m = Dot(wi, m), wo_m = Dot(wo, m), denom = wi_m + eta * wo_m;
  const float value = (1.0f - f) * d * g * wi_m * wo_m / (cos_i * cos_o * denom * denom);
  return b.specular_transmittance.Eval(at) * std::fabs(value);
}

float RoughDielectricPdf(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  const float cos_i = wi.z, cos_o = wo.z;
  if (cos_i == 0) return 0.0f;
  const float eta_int = b.int_ior / b.ext_ior;
  const bool reflect = cos_i * cos_o > 0;
  const float eta = cos_i > 0 ? eta_int : 1.0f / eta_int;
  const Vec3 m = HalfVector(wi, wo, eta, reflect);
  const float wi_m = Dot(wi, m), wo_m = Dot(wo, m);
  // Only configurations whose microfacet both directions see from the right side.
  if (!(wi_m * cos_i > 0 && wo_m * cos_o > 0)) return 0.0f;
  const float denom = wi_m + eta * wo_m;
  const float dwh_dwo = reflect ? 1.0f / (4.0f * wo_m) : eta * eta * wo_m / (denom * denom);
  const MicrofacetDistribution sampling = SamplingDistribution(b.MicrofacetAt(at), cos_i);
  const float f = FresnelRelativeR(wi_m, eta_int);
  const float pdf = sampling.Pdf(wi * SignOf(cos_i), m) * (reflect ? f : 1.0f - f);
  return std::fabs(pdf * dwh_dwo);
}

bool RoughDielectricSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out) {
  const float cos_i = wi.z;
  if (cos_i == 0) return false;
  const float eta_int = b.int_ior / b.ext_ior;
  const MicrofacetDistribution distr = b.MicrofacetAt(at);
  const MicrofacetDistribution sampling = SamplingDistribution(distr, cos_i);
  const MicrofacetSample ms = sampling.Sample(wi * SignOf(cos_i), u);
  if (!(ms.pdf > 0)) return false;
  const Vec3 m = ms.m;
  const float wi_m = Dot(wi, m);
  // A normal drawn from all normals may face away from wi: Mitsuba gives it weight 0
  // (G1(wi, m) = 0) and Pdf counts no such sample.
  if (!(wi_m * cos_i > 0)) return false;
  const RelativeFresnel fr = FresnelRelative(wi_m, eta_int);
  const bool reflect = LobeNumber(u) < fr.r;
  float dwh_dwo;
  Vec3 weight;
  if (reflect) {
    out->wo = m * (2.0f * wi_m) - wi;
    if (!(out->wo.z * cos_i > 0)) return false;  // reflected through the macro-surface
    out->eta = 1.0f;
    out->pdf = ms.pdf * fr.r;
    weight = b.specular_reflectance.Eval(at);
    dwh_dwo = 1.0f / (4.0f * Dot(out->wo, m));
  } else {
    out->wo = m * (wi_m * fr.eta_ti + fr.cos_t) - wi * fr.eta_ti;
    if (!(out->wo.z * cos_i < 0)) return false;  // refracted back to wi's side
    out->eta = fr.eta_it;
    out->pdf = ms.pdf * (1.0f - fr.r);
    // Radiance scales by (ηi/ηt)² across the interface.
    weight = b.specular_transmittance.Eval(at) * (fr.eta_ti * fr.eta_ti);
    const float wo_m = Dot(out->wo, m), denom = wi_m + fr.eta_it * wo_m;
    dwh_dwo = fr.eta_it * fr.eta_it * wo_m / (denom * denom);
  }
  // f·|cos θo|/pdf: with visible normals D, G1(wi) and the Jacobian cancel (Heitz & d'Eon
  // 2014), leaving G1(wo). Sampling all normals (by the widened D_s cos θm) leaves
  // G |wi·m| D / (|cos θi| cos θm D_s); Mitsuba's code drops the D/D_s there, lanes keeps the
  // sample consistent with Eval and Pdf.
  if (distr.sample_visible()) {
    weight = weight * distr.G1(out->wo, m);
  } else {
    weight = weight * (distr.G(wi, out->wo, m) * std::fabs(wi_m) * distr.D(m) / (std::fabs(cos_i) * m.z * sampling.D(m)));
  }
  out->pdf *= std::fabs(dwh_dwo);
  out->weight = weight;
  return out->pdf > 0 && IsFinite(weight);
}

}  // namespace lanes::lobes
