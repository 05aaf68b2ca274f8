#pragma once
// Warps from the unit square to points and directions, each with the density it produces
// (per unit area for planar warps, per unit solid angle for directions). Every sampling
// function has its density next to it; the χ² tests (harness/chi2.h, `lanes warptest`) check
// each pair against the other.

#include <algorithm>
#include <cmath>

#include "core/microfacet.h"
#include "core/vec.h"

namespace lanes {

/// The identity map of [0,1)²: the reference a χ² test of the test itself starts from.
inline Vec2 SquareToUniformSquare(Vec2 u) { return u; }
/// Density of SquareToUniformSquare: 1 on [0,1]², 0 elsewhere.
inline float UniformSquarePdf(Vec2 p) {
  return (p.x >= 0 && p.x <= 1 && p.y >= 0 && p.y <= 1) ? 1.0f : 0.0f;
}

/// The 1D tent of [-1, 1] by inverting its CDF: one coordinate of a tent-filter offset.
inline float IntervalToTent(float u) {
  // Each half of the tent carries half the mass; the inverse CDF of the half is 1 - sqrt(·).
  return u < 0.5f ? std::sqrt(2.0f * u) - 1.0f : 1.0f - std::sqrt(2.0f - 2.0f * u);
}
/// Separable 2D tent on [-1, 1]², density (1 - |x|)(1 - |y|).
inline Vec2 SquareToTent(Vec2 u) { return {IntervalToTent(u.x), IntervalToTent(u.y)}; }
/// Density of SquareToTent.
inline float TentPdf(Vec2 p) {
  return std::max(0.0f, 1.0f - std::fabs(p.x)) * std::max(0.0f, 1.0f - std::fabs(p.y));
}

/// Uniform point on the unit disk (polar map).
inline Vec2 SquareToUniformDisk(Vec2 u) {
  float r = std::sqrt(u.x);
  float phi = 2.0f * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi)};
}
/// Density of SquareToUniformDisk: 1/π inside the unit disk.
inline float UniformDiskPdf(Vec2 p) { return p.x * p.x + p.y * p.y <= 1.0f ? kInvPi : 0.0f; }

/// Uniform direction on the unit sphere (Archimedes: z is uniform in [-1, 1]).
inline Vec3 SquareToUniformSphere(Vec2 u) {
  float z = 1.0f - 2.0f * u.x;
  float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  float phi = 2.0f * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}
/// Density of SquareToUniformSphere: 1/(4π) everywhere.
inline float UniformSpherePdf(Vec3) { return 0.25f * kInvPi; }

/// Uniform direction on the +z hemisphere.
inline Vec3 SquareToUniformHemisphere(Vec2 u) {
  float z = u.x;
  float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  float phi = 2.0f * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}
/// Density of SquareToUniformHemisphere: 1/(2π) above the xy plane.
inline float UniformHemispherePdf(Vec3 v) { return v.z >= 0 ? 0.5f * kInvPi : 0.0f; }

/// Cosine-weighted direction on the +z hemisphere (Malley's method).
inline Vec3 SquareToCosineHemisphere(Vec2 u) {
  Vec2 d = SquareToUniformDisk(u);
  float z = std::sqrt(std::max(0.0f, 1.0f - d.x * d.x - d.y * d.y));
  return {d.x, d.y, z};
}
/// Density of SquareToCosineHemisphere: cos θ/π.
inline float CosineHemispherePdf(Vec3 v) { return v.z >= 0 ? v.z * kInvPi : 0.0f; }

/// A microfacet normal from the Beckmann distribution, D(wh)·cos θh as density (so the
/// projected normal density integrates to 1), by inverting tan²θ = −α² ln(1 − u); Walter et
/// al. 2007, "Microfacet Models for Refraction through Rough Surfaces", eq. 28.
inline Vec3 SquareToBeckmann(Vec2 u, float alpha) {
  // u.x is below 1, but a caller's rescaled number may round up to it: keep log1p finite.
  const float tan2 = -alpha * alpha * std::log1p(-std::min(u.x, 0x1.fffffep-1f));
  const float cos_theta = 1.0f / std::sqrt(1.0f + tan2);
  const float sin_theta = std::sqrt(std::max(0.0f, 1.0f - cos_theta * cos_theta));
  const float phi = 2.0f * kPi * u.y;
  return {sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta};
}
/// Density of SquareToBeckmann: D(m)·cos θm for m.z > 0.
inline float BeckmannPdf(Vec3 m, float alpha) { return BeckmannD(m, alpha) * m.z; }

/// A GGX normal from the distribution of normals visible from wi (wi.z > 0), density
/// G1(wi)·max(0, wi·m)·D(m)/wi.z; Heitz 2018, "Sampling the GGX Distribution of Visible
/// Normals", JCGT 7(4), listing 1, for the isotropic case.
inline Vec3 SquareToGgxVisibleNormal(Vec2 u, Vec3 wi, float alpha) {
  // Stretch the view direction into the configuration where the roughness is 1 (a hemisphere).
  const Vec3 vh = Normalize(Vec3(alpha * wi.x, alpha * wi.y, wi.z));
  // An orthonormal basis about vh; at normal incidence any tangent will do.
  const float len2 = vh.x * vh.x + vh.y * vh.y;
  const Vec3 t1 = len2 > 0 ? Vec3(-vh.y, vh.x, 0) / std::sqrt(len2) : Vec3(1, 0, 0);
  const Vec3 t2 = Cross(vh, t1);
  // A uniform disk point, with its second half squeezed onto the visible part of the
  // projected hemisphere.
  const float r = std::sqrt(u.x), phi = 2.0f * kPi * u.y;
  const float p1 = r * std::cos(phi);
  const float s = 0.5f * (1.0f + vh.z);
  const float p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * r * std::sin(phi);
  const Vec3 nh = t1 * p1 + t2 * p2 + vh * std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2));
  // Unstretch back to the roughness-alpha configuration.
  return Normalize(Vec3(alpha * nh.x, alpha * nh.y, std::max(1e-7f, nh.z)));
}
/// Density of SquareToGgxVisibleNormal (per unit solid angle of m).
inline float GgxVisibleNormalPdf(Vec3 wi, Vec3 m, float alpha) {
  if (!(wi.z > 0)) return 0.0f;
  const float wi_m = Dot(wi, m);
  if (!(wi_m > 0)) return 0.0f;
  return GgxG1(wi, alpha) * wi_m * GgxD(m, alpha) / wi.z;
}

}  // namespace lanes
