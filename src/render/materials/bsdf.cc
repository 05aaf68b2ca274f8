// Bsdf's tagged dispatch: one switch per query onto the families of bsdf_lobes.h, with
// Mitsuba's `twosided` mirroring applied first.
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

}  // namespace

Vec3 Bsdf::Eval(Vec3 wi, Vec3 wo, const TexturePoint& at) const {
  // Mitsuba's twosided: seen from behind, the surface is the front side mirrored.
  if (two_sided && wi.z < 0) { wi = FlipZ(wi); wo = FlipZ(wo); }
  switch (type) {
    case BsdfType::kDiffuse: return lobes::DiffuseEval(*this, wi, wo, at);
    case BsdfType::kMicrofacet: return lobes::NoriMicrofacetEval(*this, wi, wo);
    case BsdfType::kRoughConductor: return lobes::RoughConductorEval(*this, wi, wo);
    case BsdfType::kPlastic: return lobes::PlasticEval(*this, wi, wo, at);
    case BsdfType::kRoughDielectric: return lobes::RoughDielectricEval(*this, wi, wo, at);
    case BsdfType::kRoughPlastic: return lobes::RoughPlasticEval(*this, wi, wo, at);
    case BsdfType::kMirror:
    case BsdfType::kDielectric:
    case BsdfType::kThinDielectric: break;
  }
  return Vec3(0.0f);
}

float Bsdf::Pdf(Vec3 wi, Vec3 wo, const TexturePoint& at) const {
  if (two_sided && wi.z < 0) { wi = FlipZ(wi); wo = FlipZ(wo); }
  switch (type) {
    case BsdfType::kDiffuse: return lobes::DiffusePdf(wi, wo);
    case BsdfType::kMicrofacet: return lobes::NoriMicrofacetPdf(*this, wi, wo);
    case BsdfType::kRoughConductor: return lobes::RoughConductorPdf(*this, wi, wo);
    case BsdfType::kPlastic: return lobes::PlasticPdf(*this, wi, wo);
    case BsdfType::kRoughDielectric: return lobes::RoughDielectricPdf(*this, wi, wo, at);
    case BsdfType::kRoughPlastic: return lobes::RoughPlasticPdf(*this, wi, wo, at);
    case BsdfType::kMirror:
    case BsdfType::kDielectric:
    case BsdfType::kThinDielectric: break;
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
    case BsdfType::kThinDielectric: return "thindielectric";
    case BsdfType::kPlastic: return "plastic";
    case BsdfType::kRoughDielectric: return "roughdielectric";
    case BsdfType::kRoughPlastic: return "roughplastic";
  }
  return "?";
}

}  // namespace lanes
