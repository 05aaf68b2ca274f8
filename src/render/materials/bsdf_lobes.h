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
bool DielectricSample(const Bsdf& b, Vec3 wi, Vec2 u, BsdfSample* out);

// nori_microfacet_lobe.cc: Nori's Beckmann lobe over a Lambertian base.
Vec3 NoriMicrofacetEval(const Bsdf& b, Vec3 wi, Vec3 wo);
float NoriMicrofacetPdf(const Bsdf& b, Vec3 wi, Vec3 wo);
bool NoriMicrofacetSample(const Bsdf& b, Vec3 wi, Vec2 u, BsdfSample* out);

// rough_conductor_lobe.cc: GGX metal.
Vec3 RoughConductorEval(const Bsdf& b, Vec3 wi, Vec3 wo);
float RoughConductorPdf(const Bsdf& b, Vec3 wi, Vec3 wo);
bool RoughConductorSample(const Bsdf& b, Vec3 wi, Vec2 u, BsdfSample* out);

// mitsuba_conductor_lobe.cc: Mitsuba's conductor (delta) and roughconductor.
Vec3 ConductorAlbedo(const Bsdf& b, const TexturePoint& at);
bool ConductorSample(const Bsdf& b, Vec3 wi, const TexturePoint& at, BsdfSample* out);
Vec3 MitsubaRoughConductorEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
float MitsubaRoughConductorPdf(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at);
bool MitsubaRoughConductorSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out);

}  // namespace lanes::lobes
