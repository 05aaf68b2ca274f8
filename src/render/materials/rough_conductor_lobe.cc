// lanes' rough conductor: GGX, height-correlated Smith G2, visible-normal sampling.
#include "render/materials/bsdf_lobes.h"

#include <algorithm>
#include <cmath>

#include "core/microfacet.h"
#include "core/warp.h"
#include "render/materials/fresnel.h"

namespace lanes::lobes {


Vec3 RoughConductorEval(const Bsdf& b, Vec3 wi, Vec3 wo) {
  if (!(wi.z > 0 && wo.z > 0)) return Vec3(0.0f);
  const Vec3 wh = Normalize(wi + wo);
  const float dg = GgxD(wh, b.alpha) * GgxG2(wi, wo, b.alpha) / (4.0f * wi.z * wo.z);
  return FresnelConductor(Dot(wi, wh), b.eta, b.k) * dg;
}

float RoughConductorPdf(const Bsdf& b, Vec3 wi, Vec3 wo) {
  if (!(wi.z > 0 && wo.z > 0)) return 0.0f;
  const Vec3 wh = Normalize(wi + wo);
  // The visible-normal density times the reflection Jacobian 1/(4 wo·wh); wo·wh = wi·wh > 0.
  return GgxVisibleNormalPdf(wi, wh, b.alpha) / (4.0f * Dot(wo, wh));
}

bool RoughConductorSample(const Bsdf& b, Vec3 wi, Vec2 u, BsdfSample* out) {
  if (!(wi.z > 0)) return false;
  const Vec3 wh = SquareToGgxVisibleNormal(u, wi, b.alpha);
  out->wo = Reflect(wi, wh);
  if (!(out->wo.z > 0)) return false;
  out->pdf = RoughConductorPdf(b, wi, out->wo);
  if (!(out->pdf > 0)) return false;
  // f·cos θo/pdf simplifies to F·G2/G1(wi) (Heitz 2018, §2): D and the cosines cancel, which
  // keeps the weight bounded even where D is huge.
  const float g = GgxG2(wi, out->wo, b.alpha) / GgxG1(wi, b.alpha);
  out->weight = FresnelConductor(Dot(wi, wh), b.eta, b.k) * g;
  return true;
}

}  // namespace lanes::lobes
