#include "render/materials/bsdf.h"

#include <algorithm>
#include <cmath>

#include "core/microfacet.h"
#include "core/warp.h"
#include "render/materials/fresnel.h"
#include "render/materials/texture.h"

namespace lanes {
namespace {

// Largest float below 1: a sample number rescaled after a lobe choice stays in [0, 1).
constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

/// Nori's split of the microfacet model: the specular lobe gets what the diffuse base leaves.
float MicrofacetKs(Vec3 kd) { return 1.0f - MaxComponent(kd); }

Vec3 DiffuseAlbedo(const Bsdf& b, Vec2 uv) { return b.albedo_texture ? b.albedo_texture->Eval(uv) : b.albedo; }

// --- Nori's microfacet: Beckmann specular lobe over a Lambertian base -------------------

Vec3 MicrofacetEval(const Bsdf& b, Vec3 wi, Vec3 wo) {
  if (!(wi.z > 0 && wo.z > 0)) return Vec3(0.0f);
  const Vec3 wh = Normalize(wi + wo);
  const float ks = MicrofacetKs(b.kd);
  const float d = BeckmannD(wh, b.alpha);
  const float f = FresnelDielectric(Dot(wh, wi), b.ext_ior, b.int_ior);
  const float g = BeckmannG1(wi, wh, b.alpha) * BeckmannG1(wo, wh, b.alpha);
  return b.kd * kInvPi + Vec3(ks * d * f * g / (4.0f * wi.z * wo.z));
}

float MicrofacetPdf(const Bsdf& b, Vec3 wi, Vec3 wo) {
  if (!(wi.z > 0 && wo.z > 0)) return 0.0f;
  const Vec3 wh = Normalize(wi + wo);
  const float ks = MicrofacetKs(b.kd);
  // Reflecting about wh maps normal density to direction density with Jacobian 1/(4 |wo·wh|)
  // (Walter et al. 2007, eq. 14).
  return ks * BeckmannPdf(wh, b.alpha) / (4.0f * std::fabs(Dot(wo, wh))) + (1.0f - ks) * wo.z * kInvPi;
}

bool MicrofacetSample(const Bsdf& b, Vec3 wi, Vec2 u, BsdfSample* out) {
  if (!(wi.z > 0)) return false;
  const float ks = MicrofacetKs(b.kd);
  // One number picks the lobe and is then stretched back to [0, 1) for that lobe's warp.
  if (u.x < ks) {
    u.x = std::min(u.x / ks, kOneMinusEpsilon);
    out->wo = Reflect(wi, SquareToBeckmann(u, b.alpha));
  } else {
    u.x = std::min((u.x - ks) / (1.0f - ks), kOneMinusEpsilon);
    out->wo = SquareToCosineHemisphere(u);
  }
  if (!(out->wo.z > 0)) return false;
  out->pdf = MicrofacetPdf(b, wi, out->wo);
  if (!(out->pdf > 0)) return false;
  out->weight = MicrofacetEval(b, wi, out->wo) * (out->wo.z / out->pdf);
  return true;
}

// --- lanes' rough conductor: GGX, height-correlated Smith G2, visible-normal sampling -----

Vec3 ConductorEval(const Bsdf& b, Vec3 wi, Vec3 wo) {
  if (!(wi.z > 0 && wo.z > 0)) return Vec3(0.0f);
  const Vec3 wh = Normalize(wi + wo);
  const float dg = GgxD(wh, b.alpha) * GgxG2(wi, wo, b.alpha) / (4.0f * wi.z * wo.z);
  return FresnelConductor(Dot(wi, wh), b.eta, b.k) * dg;
}

float ConductorPdf(const Bsdf& b, Vec3 wi, Vec3 wo) {
  if (!(wi.z > 0 && wo.z > 0)) return 0.0f;
  const Vec3 wh = Normalize(wi + wo);
  // The visible-normal density times the reflection Jacobian 1/(4 wo·wh); wo·wh = wi·wh > 0.
  return GgxVisibleNormalPdf(wi, wh, b.alpha) / (4.0f * Dot(wo, wh));
}

bool ConductorSample(const Bsdf& b, Vec3 wi, Vec2 u, BsdfSample* out) {
  if (!(wi.z > 0)) return false;
  const Vec3 wh = SquareToGgxVisibleNormal(u, wi, b.alpha);
  out->wo = Reflect(wi, wh);
  if (!(out->wo.z > 0)) return false;
  out->pdf = ConductorPdf(b, wi, out->wo);
  if (!(out->pdf > 0)) return false;
  // f·cos θo/pdf simplifies to F·G2/G1(wi) (Heitz 2018, §2): D and the cosines cancel, which
  // keeps the weight bounded even where D is huge.
  const float g = GgxG2(wi, out->wo, b.alpha) / GgxG1(wi, b.alpha);
  out->weight = FresnelConductor(Dot(wi, wh), b.eta, b.k) * g;
  return true;
}

// --- Smooth dielectric ----------------------------------------------------------------------

bool DielectricSample(const Bsdf& b, Vec3 wi, Vec2 u, BsdfSample* out) {
  float cos_t = 0;
  const float f = FresnelDielectric(wi.z, b.ext_ior, b.int_ior, &cos_t);
  out->delta = true;
  if (u.x < f) {
    out->wo = Vec3(-wi.x, -wi.y, wi.z);
    out->weight = Vec3(1.0f);
    out->pdf = f;
    out->eta = 1.0f;
    return true;
  }
  // Refraction (Snell): wo = −η wi + (η cos θi − cos θt) n with η = ηi/ηt and n on wi's side.
  const bool entering = wi.z > 0;
  const float eta_i = entering ? b.ext_ior : b.int_ior;
  const float eta_t = entering ? b.int_ior : b.ext_ior;
  const float eta = eta_i / eta_t;
  const float z = entering ? -cos_t : cos_t;
  out->wo = Vec3(-eta * wi.x, -eta * wi.y, z);
  // Radiance is compressed into the smaller solid angle of the denser medium: L scales by
  // (ηi/ηt)² (Veach 1997, "Robust Monte Carlo Methods for Light Transport Simulation", §5.2).
  out->weight = Vec3(eta * eta);
  out->pdf = 1.0f - f;
  out->eta = eta_t / eta_i;
  return true;
}

}  // namespace

namespace {
Vec3 FlipZ(Vec3 v) { return Vec3(v.x, v.y, -v.z); }
}  // namespace

Vec3 Bsdf::Eval(Vec3 wi, Vec3 wo, Vec2 uv) const {
  // Mitsuba's twosided: seen from behind, the surface is the front side mirrored.
  if (two_sided && wi.z < 0) { wi = FlipZ(wi); wo = FlipZ(wo); }
  switch (type) {
    case BsdfType::kDiffuse:
      if (!(wi.z > 0 && wo.z > 0)) return Vec3(0.0f);
      return DiffuseAlbedo(*this, uv) * kInvPi;
    case BsdfType::kMicrofacet:
      return MicrofacetEval(*this, wi, wo);
    case BsdfType::kRoughConductor:
      return ConductorEval(*this, wi, wo);
    case BsdfType::kMirror:
    case BsdfType::kDielectric:
      break;
  }
  return Vec3(0.0f);
}

float Bsdf::Pdf(Vec3 wi, Vec3 wo) const {
  if (two_sided && wi.z < 0) { wi = FlipZ(wi); wo = FlipZ(wo); }
  switch (type) {
    case BsdfType::kDiffuse:
      if (!(wi.z > 0 && wo.z > 0)) return 0.0f;
      return wo.z * kInvPi;
    case BsdfType::kMicrofacet:
      return MicrofacetPdf(*this, wi, wo);
    case BsdfType::kRoughConductor:
      return ConductorPdf(*this, wi, wo);
    case BsdfType::kMirror:
    case BsdfType::kDielectric:
      break;
  }
  return 0.0f;
}

namespace {
bool SampleFrontSide(const Bsdf& b, Vec3 wi, Vec2 u, Vec2 uv, BsdfSample* out) {
  *out = BsdfSample{};
  bool ok = false;
  switch (b.type) {
    case BsdfType::kDiffuse:
      if (!(wi.z > 0)) break;
      out->wo = SquareToCosineHemisphere(u);
      out->pdf = CosineHemispherePdf(out->wo);
      ok = out->wo.z > 0;
      // f·cos/pdf = (albedo/π)·cos/(cos/π).
      if (ok) out->weight = DiffuseAlbedo(b, uv);
      break;
    case BsdfType::kMirror:
      if (!(wi.z > 0)) break;
      out->wo = Vec3(-wi.x, -wi.y, wi.z);
      out->weight = Vec3(1.0f);
      out->pdf = 1.0f;
      out->delta = true;
      ok = true;
      break;
    case BsdfType::kDielectric:
      ok = DielectricSample(b, wi, u, out);
      break;
    case BsdfType::kMicrofacet:
      ok = MicrofacetSample(b, wi, u, out);
      break;
    case BsdfType::kRoughConductor:
      ok = ConductorSample(b, wi, u, out);
      break;
  }
  if (!ok) {
    out->weight = Vec3(0.0f);
    out->pdf = 0.0f;
  }
  return ok;
}
}  // namespace

bool Bsdf::Sample(Vec3 wi, Vec2 u, Vec2 uv, BsdfSample* out) const {
  if (two_sided && wi.z < 0) {
    const bool ok = SampleFrontSide(*this, FlipZ(wi), u, uv, out);
    out->wo = FlipZ(out->wo);
    return ok;
  }
  return SampleFrontSide(*this, wi, u, uv, out);
}

Vec3 Bsdf::Albedo(Vec2 uv) const {
  switch (type) {
    case BsdfType::kDiffuse:
      return DiffuseAlbedo(*this, uv);
    case BsdfType::kMicrofacet:
      return kd;
    case BsdfType::kRoughConductor:
      // A metal's colour is its reflectance; normal incidence is what a viewer sees head-on.
      return FresnelConductor(1.0f, eta, k);
    case BsdfType::kMirror:
    case BsdfType::kDielectric:
      break;
  }
  return Vec3(1.0f);
}

const char* BsdfTypeName(BsdfType type) {
  switch (type) {
    case BsdfType::kDiffuse: return "diffuse";
    case BsdfType::kMirror: return "mirror";
    case BsdfType::kDielectric: return "dielectric";
    case BsdfType::kMicrofacet: return "microfacet";
    case BsdfType::kRoughConductor: return "roughconductor";
  }
  return "?";
}

}  // namespace lanes
