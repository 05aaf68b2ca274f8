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

}  // namespace lanes::lobes
