#pragma once
// The dielectric Fresnel terms in the relative-index form Mitsuba 3's dielectrics and plastics
// use (one eta = ηint/ηext, the side chosen by the sign of cos θi), and the diffuse Fresnel
// reflectance of its plastics. The formulas are Mitsuba 3's documented definitions
// (include/mitsuba/render/fresnel.h): the exact unpolarised Fresnel equations, and the fits of
// Egan & Hilgeman (1973) and d'Eon & Irving (2011) for the hemispherical average.

#include <cmath>

namespace lanes {

/// One evaluation of the Fresnel equations at a dielectric interface.
struct RelativeFresnel {
  float r = 1.0f;      ///< unpolarised reflectance (1 under total internal reflection)
  float cos_t = 0.0f;  ///< signed cosine of the refracted direction (opposite side to wi; 0 under TIR)
  float eta_it = 1.0f; ///< relative index in the direction of travel, ηt/ηi
  float eta_ti = 1.0f; ///< its reciprocal ηi/ηt: the scale of the refracted direction's x, y
};

/// The Fresnel equations for light arriving at signed cosine cos_theta_i (> 0: from the side of
/// the normal, the exterior) on an interface of relative index eta = ηint/ηext. An index-matched
/// interface (eta = 1) reflects nothing; grazing incidence (cos θi = 0) reflects everything.
inline RelativeFresnel FresnelRelative(float cos_theta_i, float eta) {
  RelativeFresnel f;
  const bool outside = cos_theta_i >= 0;
  f.eta_it = outside ? eta : 1.0f / eta;
  f.eta_ti = outside ? 1.0f / eta : eta;
  const float cos_t2 = 1.0f - (1.0f - cos_theta_i * cos_theta_i) * (f.eta_ti * f.eta_ti);
  const float ci = std::fabs(cos_theta_i);
  const float ct = std::sqrt(std::fmax(0.0f, cos_t2));
  if (eta == 1.0f || ci == 0.0f) {
    f.r = eta == 1.0f ? 0.0f : 1.0f;
  } else {
    const float a_s = (ci - f.eta_it * ct) / (ci + f.eta_it * ct);
    const float a_p = (ct - f.eta_it * ci) / (ct + f.eta_it * ci);
    f.r = 0.5f * (a_s * a_s + a_p * a_p);
  }
  f.cos_t = outside ? -ct : ct;
  return f;
}

/// The Fresnel reflectance alone (FresnelRelative(...).r).
inline float FresnelRelativeR(float cos_theta_i, float eta) { return FresnelRelative(cos_theta_i, eta).r; }

/// Mitsuba's "Fdr": the fraction of diffuse (cosine-weighted) light arriving at an interface of
/// relative index eta that it reflects, by the fits Mitsuba chooses: Egan & Hilgeman below
/// eta = 1, d'Eon & Irving above.
inline float FresnelDiffuseReflectance(float eta) {
  if (eta < 1.0f) return -1.4399f * (eta * eta) + 0.7099f * eta + 0.6681f + 0.0636f / eta;
  const float i1 = 1.0f / eta, i2 = i1 * i1, i3 = i2 * i1, i4 = i3 * i1, i5 = i4 * i1;
  return 0.919317f - 3.4793f * i1 + 6.75335f * i2 - 7.80989f * i3 + 4.98554f * i4 - 1.36881f * i5;
}

}  // namespace lanes
