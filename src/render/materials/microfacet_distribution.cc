// Mitsuba 3's Beckmann and GGX microfacet distributions; see the header for the definitions
// and their sources.
#include "render/materials/microfacet_distribution.h"

#include <algorithm>
#include <cmath>

#include "render/camera/camera_model.h"  // SquareToConcentricDisk, Mitsuba's concentric map

namespace lanes {
namespace {

constexpr float kInvSqrtPi = 0.564189583547756286948f;
constexpr float kMinAlpha = 1e-4f;  // Mitsuba clamps the roughness here
constexpr float kFloatEpsilon = 0x1p-24f;  // Dr.Jit's Epsilon<float>: half an ulp of 1

float Sqr(float x) { return x * x; }
float SafeSqrt(float x) { return std::sqrt(std::max(0.0f, x)); }

}  // namespace

float ErfInv(float x) {
  // Giles' two branches: a polynomial in w − 2.5 near the centre, in √w − 3 in the tails.
  float w = -std::log((1.0f - x) * (1.0f + x));
  float p;
  if (w < 5.0f) {
    w -= 2.5f;
    p = 2.81022636e-08f;
    p = 3.43273939e-07f + p * w;
    p = -3.5233877e-06f + p * w;
    p = -4.39150654e-06f + p * w;
    p = 0.00021858087f + p * w;
    p = -0.00125372503f + p * w;
    p = -0.00417768164f + p * w;
    p = 0.246640727f + p * w;
    p = 1.50140941f + p * w;
  } else {
    w = std::sqrt(w) - 3.0f;
    p = -0.000200214257f;
    p = 0.000100950558f + p * w;
    p = 0.00134934322f + p * w;
    p = -0.00367342844f + p * w;
    p = 0.00573950773f + p * w;
    p = -0.0076224613f + p * w;
    p = 0.00943887047f + p * w;
    p = 1.00167406f + p * w;
    p = 2.83297682f + p * w;
  }
  return p * x;
}

MicrofacetDistribution::MicrofacetDistribution(MicrofacetType type, float alpha_u, float alpha_v,
                                               bool sample_visible)
    : type_(type),
      alpha_u_(std::max(alpha_u, kMinAlpha)),
      alpha_v_(std::max(alpha_v, kMinAlpha)),
      sample_visible_(sample_visible) {}

float MicrofacetDistribution::D(Vec3 m) const {
  const float cos_theta = m.z, cos2 = cos_theta * cos_theta;
  const float xu = m.x / alpha_u_, yv = m.y / alpha_v_;
  float result;
  if (type_ == MicrofacetType::kBeckmann) {
    result = std::exp(-(xu * xu + yv * yv) / cos2) / (kPi * alpha_u_ * alpha_v_ * cos2 * cos2);
  } else {
    result = 1.0f / (kPi * alpha_u_ * alpha_v_ * Sqr(xu * xu + yv * yv + cos2));
  }
  // Also 0 below the horizon (cos θ <= 0) and for the NaN of 0/0 at the horizon.
  return result * cos_theta > 1e-20f ? result : 0.0f;
}

float MicrofacetDistribution::G1(Vec3 v, Vec3 m) const {
  if (Dot(v, m) * v.z <= 0.0f) return 0.0f;  // the back of the microfacet is never visible
  const float xy_alpha2 = Sqr(alpha_u_ * v.x) + Sqr(alpha_v_ * v.y);
  if (xy_alpha2 == 0.0f) return 1.0f;  // normal incidence: nothing masks
  const float tan_theta_alpha2 = xy_alpha2 / (v.z * v.z);
  if (type_ == MicrofacetType::kBeckmann) {
    const float a = 1.0f / std::sqrt(tan_theta_alpha2), a2 = a * a;
    if (a >= 1.6f) return 1.0f;
    return (3.535f * a + 2.181f * a2) / (1.0f + 2.276f * a + 2.577f * a2);
  }
  return 2.0f / (1.0f + std::sqrt(1.0f + tan_theta_alpha2));
}

float MicrofacetDistribution::Pdf(Vec3 wi, Vec3 m) const {
  const float d = D(m);
  if (sample_visible_) return d * G1(wi, m) * std::fabs(Dot(wi, m)) / wi.z;
  return d * m.z;
}

Vec2 MicrofacetDistribution::SampleVisible11(float cos_theta_i, Vec2 u) const {
  if (type_ == MicrofacetType::kBeckmann) {
    // Jakob's inversion: Newton's method on the slope CDF, parametrised in the erf domain
    // (which is smooth in u, unlike the original routine), from the exact solution at
    // grazing incidence.
    const float tan_theta_i = SafeSqrt(1.0f - cos_theta_i * cos_theta_i) / cos_theta_i;
    const float cot_theta_i = 1.0f / tan_theta_i;
    const float maxval = std::erf(cot_theta_i);
    u.x = std::clamp(u.x, 1e-6f, 1.0f - 1e-6f);
    u.y = std::clamp(u.y, 1e-6f, 1.0f - 1e-6f);
    float x = maxval - (maxval + 1.0f) * std::erf(std::sqrt(-std::log(u.x)));
    u.x *= 1.0f + maxval + kInvSqrtPi * tan_theta_i * std::exp(-cot_theta_i * cot_theta_i);
    for (int i = 0; i < 3; ++i) {
      const float slope = ErfInv(x);
      const float value = 1.0f + x + kInvSqrtPi * tan_theta_i * std::exp(-slope * slope) - u.x;
      const float derivative = 1.0f - slope * tan_theta_i;
      x -= value / derivative;
    }
    return Vec2(ErfInv(x), ErfInv(2.0f * u.y - 1.0f));
  }
  // Heitz 2017: a uniform point of the projected hemisphere seen from wi, built from a disk
  // whose far half is squashed by (1 + cos θi)/2, then converted to a slope.
  Vec2 p = SquareToConcentricDisk(u);
  const float s = 0.5f * (1.0f + cos_theta_i);
  p.y = (1.0f - s) * SafeSqrt(1.0f - p.x * p.x) + s * p.y;
  const float z = SafeSqrt(1.0f - p.x * p.x - p.y * p.y);
  const float sin_theta_i = SafeSqrt(1.0f - cos_theta_i * cos_theta_i);
  const float norm = 1.0f / (sin_theta_i * p.y + cos_theta_i * z);
  return Vec2((cos_theta_i * p.y - sin_theta_i * z) * norm, p.x * norm);
}

MicrofacetSample MicrofacetDistribution::Sample(Vec3 wi, Vec2 u) const {
  MicrofacetSample out;
  if (!sample_visible_) {
    float sin_phi, cos_phi, alpha2;
    if (IsIsotropic()) {
      sin_phi = std::sin(2.0f * kPi * u.y);
      cos_phi = std::cos(2.0f * kPi * u.y);
      alpha2 = alpha_u_ * alpha_u_;
    } else {
      // The azimuth marginal of an elliptical distribution: tan φ = (α_v/α_u) tan 2πu.y,
      // with the quadrant of 2πu.y kept by the sign of cos φ.
      const float tmp = alpha_v_ / alpha_u_ * std::tan(2.0f * kPi * u.y);
      cos_phi = std::copysign(1.0f / std::sqrt(tmp * tmp + 1.0f), std::fabs(u.y - 0.5f) - 0.25f);
      sin_phi = cos_phi * tmp;
      alpha2 = 1.0f / (Sqr(cos_phi / alpha_u_) + Sqr(sin_phi / alpha_v_));
    }
    float cos_theta;
    if (type_ == MicrofacetType::kBeckmann) {
      cos_theta = 1.0f / std::sqrt(1.0f - alpha2 * std::log(1.0f - u.x));
      const float cos3 = std::max(cos_theta * cos_theta * cos_theta, 1e-20f);
      out.pdf = (1.0f - u.x) / (kPi * alpha_u_ * alpha_v_ * cos3);
    } else {
      const float tan2 = alpha2 * u.x / (1.0f - u.x);
      cos_theta = 1.0f / std::sqrt(1.0f + tan2);
      const float cos3 = std::max(cos_theta * cos_theta * cos_theta, 1e-20f);
      out.pdf = 1.0f / (kPi * alpha_u_ * alpha_v_ * cos3 * Sqr(1.0f + tan2 / alpha2));
    }
    const float sin_theta = SafeSqrt(1.0f - cos_theta * cos_theta);
    out.m = Vec3(cos_phi * sin_theta, sin_phi * sin_theta, cos_theta);
    return out;
  }
  // 1. Stretch wi into the configuration of the α = 1 distribution.
  const Vec3 wi_p = Normalize(Vec3(alpha_u_ * wi.x, alpha_v_ * wi.y, wi.z));
  const float sin2 = 1.0f - wi_p.z * wi_p.z;
  float cos_phi = 1.0f, sin_phi = 0.0f;
  if (std::fabs(sin2) > 4.0f * kFloatEpsilon) {
    const float inv_sin = 1.0f / std::sqrt(sin2);
    cos_phi = std::clamp(wi_p.x * inv_sin, -1.0f, 1.0f);
    sin_phi = std::clamp(wi_p.y * inv_sin, -1.0f, 1.0f);
  }
  // 2. Slopes of the visible normals for that incidence (in its own azimuth).
  const Vec2 slope = SampleVisible11(wi_p.z, u);
  // 3. Rotate back to wi's azimuth and unstretch.
  const float sx = (cos_phi * slope.x - sin_phi * slope.y) * alpha_u_;
  const float sy = (sin_phi * slope.x + cos_phi * slope.y) * alpha_v_;
  // 4. The normal of that slope, and its density.
  out.m = Normalize(Vec3(-sx, -sy, 1.0f));
  out.pdf = D(out.m) * G1(wi, out.m) * std::fabs(Dot(wi, out.m)) / wi.z;
  return out;
}

}  // namespace lanes
