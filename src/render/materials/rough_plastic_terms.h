#pragma once
// What Mitsuba 3's roughplastic precomputes once per BSDF (src/bsdfs/roughplastic.cpp,
// parameters_changed; include/mitsuba/render/microfacet.h, eval_reflectance and
// eval_transmittance): how much of the light arriving at the rough coat gets into it, per
// incidence cosine, and how much diffuse light inside it reflects back down.

#include <array>

#include "render/materials/bsdf.h"
#include "render/materials/microfacet_distribution.h"

namespace lanes {

/// The rough coat's transmittance table and internal reflectance, for one distribution,
/// roughness and relative index.
struct RoughPlasticTerms {
  static constexpr int kResolution = 64;  ///< Mitsuba's MI_ROUGH_TRANSMITTANCE_RES
  /// At cos θ = max(1e-6, i/63): the fraction of light arriving from outside that the rough
  /// interface transmits, ∫ G1(wo, m)(1 − F(wi·m)) over visible normals m, wo the refraction.
  std::array<float, kResolution> external_transmittance{};
  /// Twice the mean over the same cosines of μ·R_int(μ), where R_int is the reflectance of
  /// the interface seen from inside (relative index 1/η): Mitsuba's hemispherical average.
  float internal_reflectance = 0.0f;

  /// external_transmittance linearly interpolated at cos θ in [0, 1] (Mitsuba's lerp_gather).
  float ExternalTransmittance(float cos_theta) const;
};

/// Computes the terms as Mitsuba does at load time: for each of the 64 cosines, Gauss–Legendre
/// quadrature of the visible-normal sampling map over [0, 1]² (32² nodes when the index seen
/// is above 1, 128² otherwise), on a visible-normal distribution of the given type and
/// (isotropic) roughness. eta = ηint/ηext.
RoughPlasticTerms ComputeRoughPlasticTerms(MicrofacetType type, float alpha, float eta);

/// Sets b->rough_plastic from b's distribution, alpha_u (a roughplastic is isotropic, its
/// roughness a constant) and int_ior / ext_ior. Call once the parameters are set. Terms are
/// shared between BSDFs with the same three values (computed once per process; thread-safe).
void PrepareRoughPlastic(Bsdf* b);

}  // namespace lanes
