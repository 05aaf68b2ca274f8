#pragma once
// χ² tests of sampling routines against the densities they claim: the warps of core/warp.h
// (what `lanes warptest` runs) and Bsdf::Sample against Bsdf::Pdf (what
// <test type="chi2test"> runs). Samples come from per-index generators, so a result depends
// on the seed alone, never on the thread count.

#include <cstdint>
#include <string>
#include <vector>

#include "harness/chi2.h"
#include "core/vec.h"
#include "render/materials/bsdf.h"

namespace lanes {

/// How a sampling χ² test is run.
struct SamplingChi2Options {
  int resolution = 10;        ///< cells along cos θ (φ gets twice as many); planar warps use 2× per axis
  double min_expected = 5;    ///< cells expecting fewer samples are pooled
  uint64_t sample_count = 0;  ///< 0: 5000 per cell
  double level = 0.01;        ///< per-test significance level (Šidák-correct it for a family)
  uint64_t seed = 0;
  uint64_t stream = 0;        ///< tells apart tests that share a seed
};

/// Samples for the test: the option's count, or 5000 per cell of a `cells`-cell table.
uint64_t SamplingChi2SampleCount(const SamplingChi2Options& options, int cells);

/// Tests bsdf.Sample(wi, ·) against bsdf.Pdf(wi, ·) over (cos θ, φ) cells; samples Sample
/// rejects are left out (and Pdf must be 0 where they would go). A delta BSDF has no density
/// to integrate, so it gets a discrete test instead: every sample must be the ideal reflection
/// or refraction of wi, and the reflect/refract split is tested against the Fresnel
/// probability with Pearson's χ² on those two outcomes.
Chi2Result Chi2TestBsdf(const Bsdf& bsdf, Vec3 wi, const SamplingChi2Options& options);

/// The warps `lanes warptest` knows.
enum class WarpKind {
  kSquare,             ///< identity on [0,1]²
  kTent,               ///< separable tent on [−1,1]²
  kDisk,               ///< uniform unit disk
  kUniformSphere,
  kUniformHemisphere,
  kCosineHemisphere,
  kBeckmann,           ///< Beckmann normals, density D·cos θ (alpha)
  kGgxVisibleNormal,   ///< GGX normals visible from wi (alpha, theta)
  kMicrofacetBrdf,     ///< Nori's microfacet BSDF sampling (alpha, kd, theta)
};

/// Parameters of the parametrised warps.
struct WarpParams {
  float alpha = 0.3f;       ///< roughness (beckmann, ggx_vndf, microfacet_brdf)
  float kd = 0.3f;          ///< grey diffuse weight (microfacet_brdf)
  float theta_deg = 30.0f;  ///< incident angle from the normal, degrees (ggx_vndf, microfacet_brdf)
};

/// Looks up a warp by its command-line name (square, tent, disk, uniform_sphere,
/// uniform_hemisphere, cosine_hemisphere, beckmann, ggx_vndf, microfacet_brdf).
bool ParseWarpKind(const std::string& name, WarpKind* kind);
/// The command-line name of a warp.
const char* WarpKindName(WarpKind kind);
/// All warp names, for messages.
std::vector<std::string> WarpKindNames();
/// Whether the warp produces points of the plane (else unit directions).
bool IsPlanarWarp(WarpKind kind);

/// Tests the samples of warp `sampler` against the density of warp `density` (normally the
/// same warp; a different one is how a negative control shows the test can fail). Both must
/// be planar or both directional.
Chi2Result Chi2TestWarp(WarpKind sampler, WarpKind density, const WarpParams& params,
                        const SamplingChi2Options& options);

}  // namespace lanes
