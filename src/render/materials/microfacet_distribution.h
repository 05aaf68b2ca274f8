#pragma once
// Mitsuba 3's microfacet normal distributions (include/mitsuba/render/microfacet.h): Beckmann
// and GGX (Trowbridge–Reitz), anisotropic, with Smith's separable masking-shadowing and two
// normal-sampling strategies. The rough Mitsuba BSDFs (roughconductor, roughdielectric,
// roughplastic) build one per shading point from their (possibly textured) roughness.
//
// Conventions, all Mitsuba's:
//  - directions and normals are in the local shading frame: z = macro-surface normal, x = the
//    tangent (dp/du), y = the bitangent. alpha_u is the roughness along x, alpha_v along y; an
//    anisotropic distribution therefore needs a frame whose x axis follows dp/du.
//  - alpha_u and alpha_v are clamped to at least 1e-4 (Mitsuba's configure()); use a smooth
//    BSDF for zero roughness.
//  - For Beckmann, alpha is the RMS slope of the microfacets.
//  - Densities are per unit solid angle of the microfacet normal m.
//
// References: Walter, Marschner, Li and Torrance, "Microfacet Models for Refraction through
// Rough Surfaces" (EGSR 2007) for D and G; Heitz and d'Eon, "Importance Sampling
// Microfacet-Based BSDFs using the Distribution of Visible Normals" (EGSR 2014) for the
// stretch/sample/unstretch structure; Jakob, "An Improved Visible Normal Sampling Routine for
// the Beckmann Distribution" (2014) for the Beckmann slope inversion; Heitz, "A Simpler and
// Exact Sampling Routine for the GGX Distribution of Visible Normals" (2017) for GGX.

#include <cstdint>

#include "core/vec.h"

namespace lanes {

/// Which normal distribution function (Mitsuba's MicrofacetType).
enum class MicrofacetType : uint8_t {
  kBeckmann,  ///< Gaussian random surface slopes; Mitsuba's default
  kGgx,       ///< GGX / Trowbridge–Reitz: long-tailed
};

/// A sampled microfacet normal and the density Pdf(wi, m) of having drawn it.
struct MicrofacetSample {
  Vec3 m{0.0f, 0.0f, 1.0f};  ///< unit microfacet normal (m.z > 0)
  float pdf = 0.0f;          ///< solid-angle density of m (Pdf(wi, m), computed along the way)
};

/// A Beckmann or GGX distribution of microfacet normals, as Mitsuba 3 defines it. A small
/// value type: construct one per shading point (it costs two clamps).
class MicrofacetDistribution {
 public:
  /// Isotropic distribution of roughness alpha (clamped to >= 1e-4).
  MicrofacetDistribution(MicrofacetType type, float alpha, bool sample_visible = true)
      : MicrofacetDistribution(type, alpha, alpha, sample_visible) {}
  /// Anisotropic distribution: alpha_u along the local x axis (tangent), alpha_v along y
  /// (bitangent), both clamped to >= 1e-4.
  MicrofacetDistribution(MicrofacetType type, float alpha_u, float alpha_v, bool sample_visible = true);

  MicrofacetType type() const { return type_; }
  float alpha_u() const { return alpha_u_; }
  float alpha_v() const { return alpha_v_; }
  /// Whether Sample draws visible normals (true, Mitsuba's default) or all normals by D·cos θ.
  bool sample_visible() const { return sample_visible_; }
  /// alpha_u == alpha_v (after clamping).
  bool IsIsotropic() const { return alpha_u_ == alpha_v_; }

  /// D(m): the microfacet normal density, normalised so that ∫ D(m) cos θm dω_m = 1 over the
  /// upper hemisphere. 0 for m.z <= 0, and 0 where D·cos θm falls below 1e-20 (Mitsuba drops
  /// those values to keep later stages finite).
  float D(Vec3 m) const;

  /// Smith's masking G1(v, m) for one direction v (any length-1 vector). GGX: the exact
  /// 2/(1 + √(1 + α_v² tan²θv)) with the projected roughness α_v² tan²θ = ((α_u v.x)² +
  /// (α_v v.y)²)/v.z². Beckmann: Mitsuba's rational approximation of the exact erf-based G1
  /// (Walter et al. 2007, eq. 27; relative error below 0.35%), with a = 1/(α_v tan θv):
  /// (3.535a + 2.181a²)/(1 + 2.276a + 2.577a²) below a = 1.6, else 1. Both are 1 at normal
  /// incidence, and 0 when v sees the back of the microfacet (v·m and v.z of opposite sign).
  float G1(Vec3 v, Vec3 m) const;

  /// Smith's separable masking-shadowing G1(wi, m)·G1(wo, m) (not height-correlated), as
  /// Mitsuba's G().
  float G(Vec3 wi, Vec3 wo, Vec3 m) const { return G1(wi, m) * G1(wo, m); }

  /// The density of Sample(wi, ·) at m: with sample_visible, the distribution of normals
  /// visible from wi, D(m)·G1(wi, m)·|wi·m|/cos θi (wi must be above the surface); otherwise
  /// D(m)·cos θm (wi unused).
  float Pdf(Vec3 wi, Vec3 m) const;

  /// Draws a microfacet normal from u in [0, 1)², by Mitsuba's routines: with sample_visible,
  /// a normal visible from wi (stretch wi by the roughness, sample the slopes of the α = 1
  /// distribution seen from it, rotate and unstretch); otherwise by D(m)·cos θm, the azimuth
  /// first (anisotropic: φ = atan((α_v/α_u) tan 2πu.y) in the right quadrant), then the
  /// elevation by inverting the marginal. Returns m and its density (equal to Pdf(wi, m) up
  /// to rounding). wi is only used with sample_visible and must then have wi.z > 0.
  MicrofacetSample Sample(Vec3 wi, Vec2 u) const;

 private:
  /// The slopes of the α = 1 distribution of visible normals for an incident direction of
  /// cosine cos_theta_i in the xz plane (Mitsuba's sample_visible_11).
  Vec2 SampleVisible11(float cos_theta_i, Vec2 u) const;

  MicrofacetType type_;
  float alpha_u_, alpha_v_;
  bool sample_visible_;
};

/// The inverse error function on (−1, 1), to single precision: M. Giles, "Approximating the
/// erfinv function" (GPU Computing Gems, 2011), its single-precision polynomial pair. The
/// Beckmann visible-normal sampler inverts erf with it.
float ErfInv(float x);

}  // namespace lanes
