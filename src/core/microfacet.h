#pragma once
// Microfacet normal distributions and their masking functions, in the local shading frame
// (z = macro-surface normal). The BSDFs (render/materials/bsdf.cc) and the normal-sampling warps
// (core/warp.h) share them, so they live below both.

#include <algorithm>
#include <cmath>

#include "core/vec.h"

namespace lanes {

/// tan²θ of a direction (∞ at the horizon), from its z alone.
inline float TanSquared(Vec3 v) {
  const float cos2 = v.z * v.z;
  return std::max(0.0f, 1.0f - cos2) / cos2;
}

/// The Beckmann distribution D(m) = exp(−tan²θ/α²)/(π α² cos⁴θ) (Walter et al. 2007,
/// "Microfacet Models for Refraction through Rough Surfaces", eq. 25); 0 below the horizon.
inline float BeckmannD(Vec3 m, float alpha) {
  if (!(m.z > 0)) return 0.0f;
  const float a2 = alpha * alpha;
  const float cos2 = m.z * m.z;
  return std::exp(-TanSquared(m) / a2) / (kPi * a2 * cos2 * cos2);
}

/// Smith masking for Beckmann in the rational approximation Nori uses (Walter et al. 2007,
/// eq. 27): with b = 1/(α tan θv), (3.535b + 2.181b²)/(1 + 2.276b + 2.577b²) below b = 1.6 and
/// 1 above; 0 when v sees the back of the microfacet m (the sidedness term χ⁺((v·m)/(v·n))).
inline float BeckmannG1(Vec3 v, Vec3 m, float alpha) {
  if (!(Dot(v, m) * v.z > 0)) return 0.0f;
  const float tan_theta = std::sqrt(TanSquared(v));
  const float b = 1.0f / (alpha * tan_theta);  // +∞ at normal incidence, which gives 1
  if (b >= 1.6f) return 1.0f;
  const float b2 = b * b;
  return (3.535f * b + 2.181f * b2) / (1.0f + 2.276f * b + 2.577f * b2);
}

/// The GGX (Trowbridge–Reitz) distribution D(m) of roughness alpha, isotropic (Walter et al.
/// 2007, eq. 33); 0 below the horizon.
inline float GgxD(Vec3 m, float alpha) {
  if (!(m.z > 0)) return 0.0f;
  const float a2 = alpha * alpha;
  // cos²θ (α² + tan²θ) without the tangent, which overflows at the horizon.
  const float t = m.z * m.z * (a2 - 1.0f) + 1.0f;
  return a2 / (kPi * t * t);
}

/// Smith's Λ for GGX (Heitz 2014, "Understanding the Masking-Shadowing Function in
/// Microfacet-Based BRDFs", eq. 72), so that G1(v) = 1/(1 + Λ(v)). Large at the horizon.
inline float GgxLambda(Vec3 v, float alpha) {
  if (!(v.z * v.z > 0)) return 1e30f;
  return 0.5f * (std::sqrt(1.0f + alpha * alpha * TanSquared(v)) - 1.0f);
}

/// Smith masking G1 of GGX for a direction v above the surface.
inline float GgxG1(Vec3 v, float alpha) { return 1.0f / (1.0f + GgxLambda(v, alpha)); }

/// Height-correlated Smith masking-shadowing G2 = 1/(1 + Λ(wi) + Λ(wo)) (Heitz 2014, eq. 99):
/// unlike the separable G1·G1 it does not count twice the occlusion of microfacets hidden from
/// both directions, which matters at grazing angles.
inline float GgxG2(Vec3 wi, Vec3 wo, float alpha) {
  return 1.0f / (1.0f + GgxLambda(wi, alpha) + GgxLambda(wo, alpha));
}

}  // namespace lanes
