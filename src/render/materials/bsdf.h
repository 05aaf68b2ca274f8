#pragma once
// Surface scattering in Nori's conventions. Directions are in the local shading frame
// (z = shading normal). wi points back along the incoming ray (toward the viewer or the
// previous vertex), wo is the sampled or queried outgoing direction (toward the light).
// Eval returns f alone (no cosine); Sample returns f·|cos θo|/pdf, the sampling weight.
//
// A Bsdf is a plain tagged value (switch on type, no virtual call per hit): integrators
// shade a batch of hits by looping over them with one of these per mesh. The dispatch is in
// bsdf.cc; each family's formulas are in their own file (bsdf_lobes.h lists them).

#include <cstdint>
#include <memory>
#include <span>

#include "core/vec.h"
#include "render/materials/microfacet_distribution.h"
#include "render/materials/texture_param.h"
#include "render/materials/texture_point.h"

namespace lanes {

class Texture;
struct RoughPlasticTerms;
struct SceneNode;

enum class BsdfType : uint8_t {
  kDiffuse,         ///< Lambertian, albedo (or an albedo texture)
  kMirror,          ///< perfect specular reflection
  kDielectric,      ///< smooth glass: exact Fresnel, reflect or refract
  kMicrofacet,      ///< Nori's Beckmann specular lobe over a diffuse base (alpha, intIOR, extIOR, kd)
  kRoughConductor,  ///< lanes' extension: GGX metal, visible-normal sampling (alpha, eta, k)
  // Mitsuba 3's composites (composite_lobes.h): each wraps nested BSDFs.
  kBlend,      ///< blendbsdf: (1 − weight)·nested[0] + weight·nested[1]
  kMask,       ///< mask: opacity·nested[0], the rest passes straight through (weight = opacity)
  kNull,       ///< null: everything passes straight through (an invisible surface)
  kTwoSided,   ///< twosided with two BSDFs: nested[0] seen from the front, nested[1] from the back
  kNormalMap,  ///< normalmap: nested[0] in the frame of a tangent-space normal texture (map)
  kBumpMap,    ///< bumpmap: nested[0] in the frame a height texture (map, bump_scale) perturbs
  kConductor,       ///< Mitsuba's smooth conductor: delta reflection, complex Fresnel (conductor_eta/k)
  kMitsubaRoughConductor,  ///< Mitsuba's roughconductor: Walter et al. over MicrofacetAt(), separable G
  kThinDielectric,  ///< Mitsuba's thindielectric: a thin pane, reflection plus straight-through transmission
  kPlastic,         ///< Mitsuba's plastic: diffuse base under a smooth dielectric coat, with internal scattering
  kRoughDielectric, ///< Mitsuba's roughdielectric: microfacet reflection and refraction (Walter et al. 2007)
  kRoughPlastic,    ///< Mitsuba's roughplastic: diffuse base under a rough dielectric coat
};

/// One sampled scattering direction.
struct BsdfSample {
  Vec3 wo;                ///< local frame
  Vec3 weight{0.0f};      ///< f·|cos θo|/pdf; for a delta lobe its throughput
  float pdf = 0.0f;       ///< solid-angle density of wo (for a delta lobe: the lobe's discrete probability)
  float eta = 1.0f;       ///< relative index of refraction crossed, ηt/ηi (1 unless the sample
                          ///< refracted), so that weight·eta² = 1 for a dielectric refraction
  bool delta = false;     ///< true if wo came from a delta lobe (no emitter-sampling MIS possible)
};

struct Bsdf {
  BsdfType type = BsdfType::kDiffuse;
  TextureParam albedo{Vec3(0.5f)};                ///< diffuse: a colour, or a texture that overrides it
  float int_ior = 1.5046f, ext_ior = 1.000277f;   ///< dielectrics, plastics, microfacet
  float alpha = 0.1f;                             ///< microfacet, roughconductor roughness
  Vec3 kd{0.5f};                                  ///< microfacet diffuse base
  Vec3 eta{0.2f, 0.92f, 1.1f};                    ///< roughconductor (default: gold)
  Vec3 k{3.9f, 2.45f, 2.14f};                     ///< roughconductor absorption
  /// Mitsuba's rough BSDFs (roughconductor, roughdielectric, roughplastic): the microfacet
  /// distribution, its roughness along the tangent (alpha_u, the local x axis, following
  /// dp/du) and the bitangent (alpha_v), each a float or a texture (Mitsuba's defaults:
  /// beckmann, 0.1, visible-normal sampling). Isotropic scenes set both to the same value.
  MicrofacetType distribution = MicrofacetType::kBeckmann;
  TextureParam alpha_u{0.1f}, alpha_v{0.1f};
  bool sample_visible = true;
  /// Mitsuba's conductors (kConductor, kMitsubaRoughConductor): the complex index of refraction
  /// eta + i·k relative to the outside, per channel, each a colour or a texture (Mitsuba's
  /// default, material "none": eta 0, k 1, which reflects everything).
  TextureParam conductor_eta{0.0f}, conductor_k{1.0f};
  /// Mitsuba's `specular_reflectance`: a factor on the specular reflection of conductor,
  /// roughconductor and the other Mitsuba BSDFs that take it (default 1).
  TextureParam specular_reflectance{1.0f};
  // Mitsuba's dielectric family and plastics. specular_reflectance above and
  // specular_transmittance default to 1, which leaves lanes' Nori-dialect dielectric
  // bit-identical (a product with 1 is exact).
  TextureParam specular_transmittance{1.0f};  ///< dielectric, thindielectric, roughdielectric: factor on transmission
  TextureParam diffuse_reflectance{0.5f};     ///< plastic, roughplastic: the diffuse base's reflectance
  /// plastics: the diffuse base's colour takes part in the internal scattering (Mitsuba's
  /// `nonlinear`), which darkens and saturates it; false divides by a colour-independent term.
  bool nonlinear = false;
  /// roughplastic: the coat's transmittance table and internal reflectance, computed once
  /// from distribution, alpha_u and the IORs (PrepareRoughPlastic, rough_plastic_terms.h).
  std::shared_ptr<const RoughPlasticTerms> rough_plastic;
  /// Mitsuba's `twosided`: a wi below the surface sees the front side mirrored (both
  /// directions' z negated) instead of nothing. Never set for a dielectric.
  bool two_sided = false;
  /// The composites' nested BSDFs (blend: [0] at weight 0, [1] at weight 1; twosided: front,
  /// back; mask, normalmap, bumpmap: [0]). Shared, so a Bsdf stays a cheap value.
  std::shared_ptr<const Bsdf> nested[2];
  TextureParam weight{0.5f};  ///< blendbsdf's weight, mask's opacity (clamped to [0, 1] where read)
  TextureParam map;           ///< normalmap's normal texture (raw RGB), bumpmap's height texture
  float bump_scale = 1.0f;    ///< bumpmap's `scale` of the height gradient

  /// True when every lobe is a delta (mirror, dielectric, thindielectric, conductor, null;
  /// composites of such only): Eval and Pdf are 0 everywhere, and there is nothing for emitter sampling to do.
  bool IsDelta() const;
  /// True when the shading frame's x axis must follow dp/du as Mitsuba's sh_frame does
  /// (normalmap, bumpmap, anisotropic lobes, or a composite holding one). Every other Bsdf
  /// shades in Frame(ns), whose rotation about ns an isotropic lobe cannot see.
  bool NeedsTangentFrame() const;
  /// True when some lobe is a delta (mirror, conductor, the dielectrics' smooth lobes, a smooth
  /// plastic's coat, the pass-through of mask and null).
  /// Such a Bsdf that is not IsDelta mixes both kinds (a mask over diffuse, a blend with a mirror).
  bool HasDeltaLobe() const;
  /// True when some lobe transmits (the dielectrics, mask, null): Mitsuba's twosided refuses these.
  bool HasTransmission() const;
  /// True when alpha_u and alpha_v may differ (distinct textures, or distinct constants): the
  /// BSDF then depends on the azimuth, and the shading frame's x axis must follow dp/du.
  bool Anisotropic() const {
    if (alpha_u.IsConstant() && alpha_v.IsConstant()) return alpha_u.value.x != alpha_v.value.x;
    return alpha_u.texture != alpha_v.texture;
  }
  /// The microfacet distribution of the Mitsuba rough BSDFs at a surface point (alpha_u and
  /// alpha_v evaluated there as floats, as Mitsuba's eval_1).
  MicrofacetDistribution MicrofacetAt(const TexturePoint& at) const {
    return MicrofacetDistribution(distribution, alpha_u.EvalFloat(at), alpha_v.EvalFloat(at), sample_visible);
  }
  /// f(wi, wo), without the cosine. at: where textures are looked up (a bare uv converts).
  Vec3 Eval(Vec3 wi, Vec3 wo, const TexturePoint& at) const;
  /// Solid-angle pdf of Sample choosing wo given wi (at matters where a texture sets a weight).
  float Pdf(Vec3 wi, Vec3 wo, const TexturePoint& at = TexturePoint()) const;
  /// Samples wo from two uniform numbers in [0,1)². Returns false (and a zero weight) when
  /// no direction can be produced (e.g. wi below the surface for a reflection-only BSDF).
  bool Sample(Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out) const;

  /// The batched forms the wavefront's shading stage calls for a run of hits on one object:
  /// element i equals the per-direction call's answer, with one dispatch on type for the
  /// whole span and textures looked up together (bsdf_batch.cc). Spans have equal sizes.
  void EvalBatch(std::span<const Vec3> wi, std::span<const Vec3> wo, std::span<const TexturePoint> at,
                 std::span<Vec3> f) const;
  void PdfBatch(std::span<const Vec3> wi, std::span<const Vec3> wo, std::span<const TexturePoint> at,
                std::span<float> pdf) const;
  /// ok[i] is Sample's return value for element i.
  void SampleBatch(std::span<const Vec3> wi, std::span<const Vec2> u, std::span<const TexturePoint> at,
                   std::span<BsdfSample> out, std::span<uint8_t> ok) const;

  /// The colour a denoiser's albedo AOV shows (diffuse albedo, kd, the normal-incidence
  /// reflectance of a conductor (times Mitsuba's specular_reflectance), a plastic's or rough
  /// plastic's diffuse_reflectance, or 1 for mirror and the dielectrics).
  Vec3 Albedo(const TexturePoint& at) const;
};

/// The scene-file name of a BSDF type ("diffuse", "roughconductor", ...), for messages.
const char* BsdfTypeName(BsdfType type);

/// Reads a <bsdf> node with Nori's defaults; a nested <texture name="albedo"> sets
/// the albedo's texture. Throws Error at the offending location for an unknown type or a bad value
/// (negative albedo, kd above 1, IOR <= 0, alpha outside (0, 4]...); warns for an albedo
/// above 1, which Nori renders.
Bsdf LoadBsdf(const SceneNode& node);

}  // namespace lanes
