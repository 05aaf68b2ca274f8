#pragma once
// Fresnel reflectance of smooth interfaces, and the ideal reflection and refraction
// directions, in the local shading frame (z = normal).

#include <algorithm>
#include <cmath>

#include "core/vec.h"

namespace lanes {

/// Unpolarised Fresnel reflectance of a dielectric interface for light arriving at cosine
/// `cos_theta_i` from the side of index `ext_ior` (cos > 0) or, for cos < 0, from the side of
/// `int_ior`. Returns 1 under total internal reflection. When `cos_theta_t` is given it
/// receives |cos θt| of the refracted direction (0 under total internal reflection).
/// The exact Fresnel equations, e.g. Born & Wolf, "Principles of Optics", §1.5.
inline float FresnelDielectric(float cos_theta_i, float ext_ior, float int_ior, float* cos_theta_t = nullptr) {
  float eta_i = ext_ior, eta_t = int_ior;
  if (cos_theta_i < 0) {
    std::swap(eta_i, eta_t);
    cos_theta_i = -cos_theta_i;
  }
  if (eta_i == eta_t) {
    // An index-matched interface reflects nothing; the general formula would leave rounding
    // residue (cos θt recomputed through sin²θ differs from cos θi in the last bits).
    if (cos_theta_t) *cos_theta_t = cos_theta_i;
    return 0.0f;
  }
  const float eta = eta_i / eta_t;
  const float sin2_t = eta * eta * std::max(0.0f, 1.0f - cos_theta_i * cos_theta_i);
  if (sin2_t >= 1.0f) {
    if (cos_theta_t) *cos_theta_t = 0.0f;
    return 1.0f;
  }
  const float cos_t = std::sqrt(1.0f - sin2_t);
  if (cos_theta_t) *cos_theta_t = cos_t;
  const float rs = (eta_i * cos_theta_i - eta_t * cos_t) / (eta_i * cos_theta_i + eta_t * cos_t);
  const float rp = (eta_t * cos_theta_i - eta_i * cos_t) / (eta_t * cos_theta_i + eta_i * cos_t);
  return 0.5f * (rs * rs + rp * rp);
}

/// Unpolarised Fresnel reflectance of a conductor of complex index eta + i·k (relative to
/// the outside medium) at incidence cosine cos_theta_i in [0, 1], one value per channel.
/// The closed form of the exact equations in terms of a² + b² = |n² − sin²θ| (Born & Wolf
/// §14.2; written out in Pharr, Jakob & Humphreys, "Physically Based Rendering", 3rd ed.,
/// §8.2.1), which needs no complex arithmetic.
inline float FresnelConductor(float cos_theta_i, float eta, float k) {
  const float c = std::clamp(cos_theta_i, 0.0f, 1.0f);
  const float cos2 = c * c, sin2 = 1.0f - cos2;
  const float t0 = eta * eta - k * k - sin2;
  const float a2b2 = std::sqrt(std::max(0.0f, t0 * t0 + 4.0f * eta * eta * k * k));
  const float a = std::sqrt(std::max(0.0f, 0.5f * (a2b2 + t0)));
  const float t1 = a2b2 + cos2, t2 = 2.0f * a * c;
  const float rs = (t1 - t2) / (t1 + t2);
  const float t3 = cos2 * a2b2 + sin2 * sin2, t4 = t2 * sin2;
  const float rp = rs * (t3 - t4) / (t3 + t4);
  return 0.5f * (rs + rp);
}
/// FresnelConductor per RGB channel.
inline Vec3 FresnelConductor(float cos_theta_i, Vec3 eta, Vec3 k) {
  return {FresnelConductor(cos_theta_i, eta.x, k.x), FresnelConductor(cos_theta_i, eta.y, k.y),
          FresnelConductor(cos_theta_i, eta.z, k.z)};
}

/// Mirror image of w about the normal n: 2(w·n)n − w (both unit; w points away from the surface).
inline Vec3 Reflect(Vec3 w, Vec3 n) { return n * (2.0f * Dot(w, n)) - w; }

}  // namespace lanes
