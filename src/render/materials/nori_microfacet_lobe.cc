// Nori's microfacet BSDF: a Beckmann specular lobe over a Lambertian base.
#include "render/materials/bsdf_lobes.h"

#include <algorithm>
#include <cmath>

#include "core/microfacet.h"
#include "core/warp.h"
#include "render/materials/fresnel.h"

namespace lanes::lobes {

namespace {
/// Nori's split of the microfacet model: the specular lobe gets what the diffuse base leaves.
float MicrofacetKs(Vec3 kd) { return 1.0f - MaxComponent(kd); }
}  // namespace


Vec3 NoriMicrofacetEval(const Bsdf& b, Vec3 wi, Vec3 wo) {
  if (!(wi.z > 0 && wo.z > 0)) return Vec3(0.0f);
  const Vec3 wh = Normalize(wi + wo);
  const float ks = MicrofacetKs(b.kd);
  const float d = BeckmannD(wh, b.alpha);
  const float f = FresnelDielectric(Dot(wh, wi), b.ext_ior, b.int_ior);
  const float g = BeckmannG1(wi, wh, b.alpha) * BeckmannG1(wo, wh, b.alpha);
  return b.kd * kInvPi + Vec3(ks * d * f * g / (4.0f * wi.z * wo.z));
}

float NoriMicrofacetPdf(const Bsdf& b, Vec3 wi, Vec3 wo) {
  if (!(wi.z > 0 && wo.z > 0)) return 0.0f;
  const Vec3 wh = Normalize(wi + wo);
  const float ks = MicrofacetKs(b.kd);
  // Reflecting about wh maps normal density to direction density with Jacobian 1/(4 |wo·wh|)
  // (Walter et al. 2007, eq. 14).
  return ks * BeckmannPdf(wh, b.alpha) / (4.0f * std::fabs(Dot(wo, wh))) + (1.0f - ks) * wo.z * kInvPi;
}

bool NoriMicrofacetSample(const Bsdf& b, Vec3 wi, Vec2 u, BsdfSample* out) {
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
  out->pdf = NoriMicrofacetPdf(b, wi, out->wo);
  if (!(out->pdf > 0)) return false;
  out->weight = NoriMicrofacetEval(b, wi, out->wo) * (out->wo.z / out->pdf);
  return true;
}

}  // namespace lanes::lobes
