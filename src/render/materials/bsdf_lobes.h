#pragma once
// The BSDF families behind Bsdf's tagged dispatch (bsdf.cc), one file each. Private to
// render/materials. Each family sees only front-side directions (wi.z may still be negative
// for the transmissive ones); bsdf.cc applies `two_sided` before calling. A Sample returns
// false and leaves *out for bsdf.cc to zero when no direction can be produced.

#include "render/materials/bsdf.h"
#include "render/materials/texture_point.h"

namespace lanes::lobes {

/// Largest float below 1: a sample number rescaled after a lobe choice stays in [0, 1).
constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

// diffuse_lobe.cc: Lambertian.
Vec3 DiffuseReflectance(const Bsdf& b, const TexturePoint& at);
Vec3 DiffuseEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
float DiffusePdf(Vec3 wi, Vec3 wo);
/// The cosine-weighted direction and its pdf, without the weight (the batch looks
/// reflectances up together).
bool DiffuseSampleDirection(Vec3 wi, Vec2 u, BsdfSample* out);
bool DiffuseSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out);

// smooth_lobes.cc: mirror and smooth dielectric (delta lobes only).
bool MirrorSample(Vec3 wi, BsdfSample* out);
bool DielectricSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out);

// thin_dielectric_lobe.cc: Mitsuba's thindielectric (delta lobes only).
bool ThinDielectricSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out);

// plastic_lobe.cc: Mitsuba's smooth plastic (a delta coat reflection over a diffuse base).
Vec3 PlasticEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
float PlasticPdf(const Bsdf& b, Vec3 wi, Vec3 wo);
bool PlasticSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out);
/// Mitsuba's plastics' lobe choice: the probability of the specular lobe when the coat
/// reflects coat_reflectance of the light at wi (F(θi) smooth, 1 − T(θi) rough), weighed by
/// w = s/(s + d) of the specular and diffuse reflectances' channel means.
float PlasticSpecularProbability(const Bsdf& b, float coat_reflectance);

// rough_dielectric_lobe.cc: Mitsuba's roughdielectric (both sides).
Vec3 RoughDielectricEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
float RoughDielectricPdf(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
bool RoughDielectricSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out);

// rough_plastic_lobe.cc: Mitsuba's roughplastic (needs b.rough_plastic).
Vec3 RoughPlasticEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
float RoughPlasticPdf(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
bool RoughPlasticSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out);

// nori_microfacet_lobe.cc: Nori's Beckmann lobe over a Lambertian base.
Vec3 NoriMicrofacetEval(const Bsdf& b, Vec3 wi, Vec3 wo);
float NoriMicrofacetPdf(const Bsdf& b, Vec3 wi, Vec3 wo);
bool NoriMicrofacetSample(const Bsdf& b, Vec3 wi, Vec2 u, BsdfSample* out);

// rough_conductor_lobe.cc: GGX metal.
Vec3 RoughConductorEval(const Bsdf& b, Vec3 wi, Vec3 wo);
float RoughConductorPdf(const Bsdf& b, Vec3 wi, Vec3 wo);
bool RoughConductorSample(const Bsdf& b, Vec3 wi, Vec2 u, BsdfSample* out);

// Mitsuba 3's composites: they call their nested BSDFs through Bsdf's own dispatch, which
// applies each nested BSDF's `two_sided` itself. One sample number (u.x) picks a lobe and is
// rescaled to [0, 1) for the nested BSDF, so Sample still takes two numbers.

/// The [0, 1]-clamped scalar value of a blend weight or an opacity at `at` (Mitsuba's
/// eval_weight / eval_opacity).
float ClampedWeight(const Bsdf& b, const TexturePoint& at);

// blend_lobe.cc: blendbsdf.
Vec3 BlendEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
float BlendPdf(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
bool BlendSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out);

// pass_through_lobes.cc: mask and null, whose pass-through lobe continues the ray unchanged.
Vec3 MaskEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
float MaskPdf(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
bool MaskSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out);
bool NullSample(Vec3 wi, BsdfSample* out);

// two_sided_lobe.cc: twosided with a different BSDF on each side.
Vec3 TwoSidedEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
float TwoSidedPdf(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
bool TwoSidedSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out);

// perturbed_frame_lobes.cc: normalmap and bumpmap, the nested BSDF in a perturbed frame.
Vec3 PerturbedEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
float PerturbedPdf(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
bool PerturbedSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out);
/// The perturbed frame of a normalmap or bumpmap Bsdf, in the local coordinates of the
/// frame at.surface holds (for tests and the frame-building code alike).
Frame PerturbedFrame(const Bsdf& b, const TexturePoint& at);
// mitsuba_conductor_lobe.cc: Mitsuba's conductor (delta) and roughconductor.
Vec3 ConductorAlbedo(const Bsdf& b, const TexturePoint& at);
bool ConductorSample(const Bsdf& b, Vec3 wi, const TexturePoint& at, BsdfSample* out);
Vec3 MitsubaRoughConductorEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
float MitsubaRoughConductorPdf(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
bool MitsubaRoughConductorSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out);

}  // namespace lanes::lobes
