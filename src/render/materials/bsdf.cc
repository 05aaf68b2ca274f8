// Bsdf's tagged dispatch: one switch per query onto the families of bsdf_lobes.h, with
// Mitsuba's `twosided` mirroring applied first. The composites recurse through these same
// switches for their nested BSDFs.
#include "render/materials/bsdf.h"

#include "render/materials/bsdf_lobes.h"
#include "render/materials/fresnel.h"

namespace lanes {
namespace {

Vec3 FlipZ(Vec3 v) { return Vec3(v.x, v.y, -v.z); }

bool SampleFrontSide(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out) {
  *out = BsdfSample{};
  bool ok = false;
  switch (b.type) {
    case BsdfType::kDiffuse: ok = lobes::DiffuseSample(b, wi, u, at, out); break;
    case BsdfType::kMirror: ok = lobes::MirrorSample(wi, out); break;
    case BsdfType::kDielectric: ok = lobes::DielectricSample(b, wi, u, at, out); break;
    case BsdfType::kMicrofacet: ok = lobes::NoriMicrofacetSample(b, wi, u, out); break;
    case BsdfType::kRoughConductor: ok = lobes::RoughConductorSample(b, wi, u, out); break;
    case BsdfType::kBlend: ok = lobes::BlendSample(b, wi, u, at, out); break;
    case BsdfType::kMask: ok = lobes::MaskSample(b, wi, u, at, out); break;
    case BsdfType::kNull: ok = lobes::NullSample(wi, out); break;
    case BsdfType::kTwoSided: ok = lobes::TwoSidedSample(b, wi, u, at, out); break;
    case BsdfType::kNormalMap:
    case BsdfType::kBumpMap: ok = lobes::PerturbedSample(b, wi, u, at, out); break;
    case BsdfType::kConductor: ok = lobes::ConductorSample(b, wi, at, out); break;
    case BsdfType::kMitsubaRoughConductor: ok = lobes::MitsubaRoughConductorSample(b, wi, u, at, out); break;
    case BsdfType::kThinDielectric: ok = lobes::ThinDielectricSample(b, wi, u, at, out); break;
    case BsdfType::kPlastic: ok = lobes::PlasticSample(b, wi, u, at, out); break;
    case BsdfType::kRoughDielectric: ok = lobes::RoughDielectricSample(b, wi, u, at, out); break;
    case BsdfType::kRoughPlastic: ok = lobes::RoughPlasticSample(b, wi, u, at, out); break;
  }
  if (!ok) {
    out->weight = Vec3(0.0f);
    out->pdf = 0.0f;
  }
  return ok;
}

/// Whether either nested BSDF satisfies `test` (an absent one does not).
template <typename Test>
bool AnyNested(const Bsdf& b, Test&& test) {
  return (b.nested[0] && test(*b.nested[0])) || (b.nested[1] && test(*b.nested[1]));
}

}  // namespace

bool Bsdf::IsDelta() const {
  switch (type) {
    case BsdfType::kMirror:
    case BsdfType::kDielectric:
    case BsdfType::kThinDielectric:
    case BsdfType::kConductor:
    case BsdfType::kNull: return true;
    case BsdfType::kBlend:
    case BsdfType::kTwoSided: return nested[0]->IsDelta() && nested[1]->IsDelta();
    // The mask's pass-through lobe is a delta too, so only its nested BSDF decides.
    case BsdfType::kMask:
    case BsdfType::kNormalMap:
    case BsdfType::kBumpMap: return nested[0]->IsDelta();
    default: return false;
  }
}

bool Bsdf::NeedsTangentFrame() const {
  if (Anisotropic() || type == BsdfType::kNormalMap || type == BsdfType::kBumpMap) return true;
  return AnyNested(*this, [](const Bsdf& n) { return n.NeedsTangentFrame(); });
}

bool Bsdf::HasDeltaLobe() const {
  // A smooth plastic's coat is a delta lobe over its diffuse base.
  if (type == BsdfType::kMirror || type == BsdfType::kDielectric || type == BsdfType::kThinDielectric ||
      type == BsdfType::kConductor || type == BsdfType::kPlastic || type == BsdfType::kMask || type == BsdfType::kNull)
    return true;
  return AnyNested(*this, [](const Bsdf& n) { return n.HasDeltaLobe(); });
}

bool Bsdf::HasTransmission() const {
  if (type == BsdfType::kDielectric || type == BsdfType::kThinDielectric || type == BsdfType::kRoughDielectric ||
      type == BsdfType::kMask || type == BsdfType::kNull)
    return true;
  return AnyNested(*this, [](const Bsdf& n) { return n.HasTransmission(); });
}

Vec3 Bsdf::Eval(Vec3 wi, Vec3 wo, const TexturePoint& at) const {
  // Mitsuba's twosided: seen from behind, the surface is the front side mirrored.
  if (two_sided && wi.z < 0) { wi = FlipZ(wi); wo = FlipZ(wo); }
  switch (type) {
    case BsdfType::kDiffuse: return lobes::DiffuseEval(*this, wi, wo, at);
    case BsdfType::kMicrofacet: return lobes::NoriMicrofacetEval(*this, wi, wo);
    case BsdfType::kRoughConductor: return lobes::RoughConductorEval(*this, wi, wo);
    case BsdfType::kBlend: return lobes::BlendEval(*this, wi, wo, at);
    case BsdfType::kMask: return lobes::MaskEval(*this, wi, wo, at);
    case BsdfType::kTwoSided: return lobes::TwoSidedEval(*this, wi, wo, at);
    case BsdfType::kNormalMap:
    case BsdfType::kBumpMap: return lobes::PerturbedEval(*this, wi, wo, at);
    case BsdfType::kMitsubaRoughConductor: return lobes::MitsubaRoughConductorEval(*this, wi, wo, at);
    case BsdfType::kPlastic: return lobes::PlasticEval(*this, wi, wo, at);
    case BsdfType::kRoughDielectric: return lobes::RoughDielectricEval(*this, wi, wo, at);
    case BsdfType::kRoughPlastic: return lobes::RoughPlasticEval(*this, wi, wo, at);
    case BsdfType::kMirror:
    case BsdfType::kDielectric:
    case BsdfType::kThinDielectric:
    case BsdfType::kNull:
    case BsdfType::kConductor: break;
  }
  return Vec3(0.0f);
}

float Bsdf::Pdf(Vec3 wi, Vec3 wo, const TexturePoint& at) const {
  if (two_sided && wi.z < 0) { wi = FlipZ(wi); wo = FlipZ(wo); }
  switch (type) {
    case BsdfType::kDiffuse: return lobes::DiffusePdf(wi, wo);
    case BsdfType::kMicrofacet: return lobes::NoriMicrofacetPdf(*this, wi, wo);
    case BsdfType::kRoughConductor: return lobes::RoughConductorPdf(*this, wi, wo);
    case BsdfType::kBlend: return lobes::BlendPdf(*this, wi, wo, at);
    case BsdfType::kMask: return lobes::MaskPdf(*this, wi, wo, at);
    case BsdfType::kTwoSided: return lobes::TwoSidedPdf(*this, wi, wo, at);
    case BsdfType::kNormalMap:
    case BsdfType::kBumpMap: return lobes::PerturbedPdf(*this, wi, wo, at);
    case BsdfType::kMitsubaRoughConductor: return lobes::MitsubaRoughConductorPdf(*this, wi, wo, at);
    case BsdfType::kPlastic: return lobes::PlasticPdf(*this, wi, wo);
    case BsdfType::kRoughDielectric: return lobes::RoughDielectricPdf(*this, wi, wo, at);
    case BsdfType::kRoughPlastic: return lobes::RoughPlasticPdf(*this, wi, wo, at);
    case BsdfType::kMirror:
    case BsdfType::kDielectric:
    case BsdfType::kThinDielectric:
    case BsdfType::kNull:
    case BsdfType::kConductor: break;
  }
  return 0.0f;
}

bool Bsdf::Sample(Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out) const {
  if (two_sided && wi.z < 0) {
    const bool ok = SampleFrontSide(*this, FlipZ(wi), u, at, out);
    out->wo = FlipZ(out->wo);
    return ok;
  }
  return SampleFrontSide(*this, wi, u, at, out);
}

Vec3 Bsdf::Albedo(const TexturePoint& at) const {
  switch (type) {
    case BsdfType::kDiffuse: return lobes::DiffuseReflectance(*this, at);
    case BsdfType::kMicrofacet: return kd;
    // A metal's colour is its reflectance; normal incidence is what a viewer sees head-on.
    case BsdfType::kRoughConductor: return FresnelConductor(1.0f, eta, k);
    case BsdfType::kBlend: {
      const float w = lobes::ClampedWeight(*this, at);
      return nested[0]->Albedo(at) * (1.0f - w) + nested[1]->Albedo(at) * w;
    }
    // Mitsuba's mask, normalmap and bumpmap report their nested BSDF's diffuse reflectance;
    // a twosided with two BSDFs, the front one's (the AOV knows no side).
    case BsdfType::kMask:
    case BsdfType::kTwoSided:
    case BsdfType::kNormalMap:
    case BsdfType::kBumpMap: return nested[0]->Albedo(at);
    case BsdfType::kNull: return Vec3(0.0f);
    case BsdfType::kConductor:
    case BsdfType::kMitsubaRoughConductor: return lobes::ConductorAlbedo(*this, at);
    case BsdfType::kPlastic:
    case BsdfType::kRoughPlastic: return diffuse_reflectance.Eval(at);
    case BsdfType::kMirror:
    case BsdfType::kDielectric:
    case BsdfType::kThinDielectric:
    case BsdfType::kRoughDielectric: break;
  }
  return Vec3(1.0f);
}

const char* BsdfTypeName(BsdfType type) {
  switch (type) {
    case BsdfType::kDiffuse: return "diffuse";
    case BsdfType::kMirror: return "mirror";
    case BsdfType::kDielectric: return "dielectric";
    case BsdfType::kMicrofacet: return "microfacet";
    case BsdfType::kRoughConductor: return "roughconductor";
    case BsdfType::kBlend: return "blendbsdf";
    case BsdfType::kMask: return "mask";
    case BsdfType::kNull: return "null";
    case BsdfType::kTwoSided: return "twosided";
    case BsdfType::kNormalMap: return "normalmap";
    case BsdfType::kBumpMap: return "bumpmap";
    case BsdfType::kConductor: return "conductor";
    case BsdfType::kMitsubaRoughConductor: return "roughconductor";
    case BsdfType::kThinDielectric: return "thindielectric";
    case BsdfType::kPlastic: return "plastic";
    case BsdfType::kRoughDielectric: return "roughdielectric";
    case BsdfType::kRoughPlastic: return "roughplastic";
  }
  return "?";
}

}  // namespace lanes
