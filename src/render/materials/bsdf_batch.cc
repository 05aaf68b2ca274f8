// Bsdf's batched queries: one switch on the type per span of hits, then a loop over the
// family's formulas (the same functions the per-direction calls use, so every element is
// bit-identical to its per-direction answer). Types without a batched case here fall back to
// the per-direction calls, which stay correct but dispatch per element.
#include <vector>

#include "render/materials/bsdf.h"
#include "render/materials/bsdf_lobes.h"
#include "render/materials/texture.h"

namespace lanes {
namespace {

Vec3 FlipZ(Vec3 v) { return Vec3(v.x, v.y, -v.z); }

/// Calls fn(i, wi, wo) for each pair, mirrored first where twosided sees the back side.
template <typename Fn>
void ForEachPair(const Bsdf& b, std::span<const Vec3> wi, std::span<const Vec3> wo, Fn&& fn) {
  for (size_t i = 0; i < wi.size(); ++i) {
    Vec3 a = wi[i], c = wo[i];
    if (b.two_sided && a.z < 0) { a = FlipZ(a); c = FlipZ(c); }
    fn(i, a, c);
  }
}

/// The front-side sample front(wi, u, at, out) for each element, with twosided's mirroring
/// and the zeroed result of a failed sample, as Bsdf::Sample does.
template <typename FrontSample>
void SampleEach(const Bsdf& b, std::span<const Vec3> wi, std::span<const Vec2> u, std::span<const TexturePoint> at,
                std::span<BsdfSample> out, std::span<uint8_t> ok, FrontSample&& front) {
  for (size_t i = 0; i < wi.size(); ++i) {
    Vec3 w = wi[i];
    const bool flip = b.two_sided && w.z < 0;
    if (flip) w = FlipZ(w);
    BsdfSample& s = out[i];
    s = BsdfSample{};
    const bool sampled = front(i, w, u[i], at[i], &s);
    if (!sampled) {
      s.weight = Vec3(0.0f);
      s.pdf = 0.0f;
    }
    if (flip) s.wo = FlipZ(s.wo);
    ok[i] = sampled ? 1 : 0;
  }
}

}  // namespace

void Bsdf::EvalBatch(std::span<const Vec3> wi, std::span<const Vec3> wo, std::span<const TexturePoint> at,
                     std::span<Vec3> f) const {
  // A family whose Eval reads (bsdf, wi, wo, at), over the whole span.
  auto each = [&](Vec3 (*eval)(const Bsdf&, Vec3, Vec3, const TexturePoint&)) {
    ForEachPair(*this, wi, wo, [&](size_t i, Vec3 a, Vec3 c) { f[i] = eval(*this, a, c, at[i]); });
  };
  switch (type) {
    case BsdfType::kDiffuse:
      albedo.EvalBatch(at, f);  // one batched texture lookup, or the constant
      ForEachPair(*this, wi, wo, [&](size_t i, Vec3 a, Vec3 c) {
        f[i] = (a.z > 0 && c.z > 0) ? f[i] * kInvPi : Vec3(0.0f);
      });
      return;
    case BsdfType::kMicrofacet:
      ForEachPair(*this, wi, wo, [&](size_t i, Vec3 a, Vec3 c) { f[i] = lobes::NoriMicrofacetEval(*this, a, c); });
      return;
    case BsdfType::kRoughConductor:
      ForEachPair(*this, wi, wo, [&](size_t i, Vec3 a, Vec3 c) { f[i] = lobes::RoughConductorEval(*this, a, c); });
      return;
    case BsdfType::kMitsubaRoughConductor: each(lobes::MitsubaRoughConductorEval); return;
    case BsdfType::kPlastic: each(lobes::PlasticEval); return;
    case BsdfType::kRoughDielectric: each(lobes::RoughDielectricEval); return;
    case BsdfType::kRoughPlastic: each(lobes::RoughPlasticEval); return;
    case BsdfType::kMirror:
    case BsdfType::kDielectric:
    case BsdfType::kThinDielectric:
    case BsdfType::kConductor:
      for (Vec3& v : f) v = Vec3(0.0f);
      return;
    case BsdfType::kBlend:
    case BsdfType::kMask:
    case BsdfType::kNull:
    case BsdfType::kTwoSided:
    case BsdfType::kNormalMap:
    case BsdfType::kBumpMap:
      break;
  }
  for (size_t i = 0; i < wi.size(); ++i) f[i] = Eval(wi[i], wo[i], at[i]);
}

void Bsdf::PdfBatch(std::span<const Vec3> wi, std::span<const Vec3> wo, std::span<const TexturePoint> at,
                    std::span<float> pdf) const {
  // A family whose Pdf reads (bsdf, wi, wo, at), over the whole span.
  auto each = [&](float (*density)(const Bsdf&, Vec3, Vec3, const TexturePoint&)) {
    ForEachPair(*this, wi, wo, [&](size_t i, Vec3 a, Vec3 c) { pdf[i] = density(*this, a, c, at[i]); });
  };
  switch (type) {
    case BsdfType::kDiffuse:
      ForEachPair(*this, wi, wo, [&](size_t i, Vec3 a, Vec3 c) { pdf[i] = lobes::DiffusePdf(a, c); });
      return;
    case BsdfType::kMicrofacet:
      ForEachPair(*this, wi, wo, [&](size_t i, Vec3 a, Vec3 c) { pdf[i] = lobes::NoriMicrofacetPdf(*this, a, c); });
      return;
    case BsdfType::kRoughConductor:
      ForEachPair(*this, wi, wo, [&](size_t i, Vec3 a, Vec3 c) { pdf[i] = lobes::RoughConductorPdf(*this, a, c); });
      return;
    case BsdfType::kMitsubaRoughConductor: each(lobes::MitsubaRoughConductorPdf); return;
    case BsdfType::kPlastic:
      ForEachPair(*this, wi, wo, [&](size_t i, Vec3 a, Vec3 c) { pdf[i] = lobes::PlasticPdf(*this, a, c); });
      return;
    case BsdfType::kRoughDielectric: each(lobes::RoughDielectricPdf); return;
    case BsdfType::kRoughPlastic: each(lobes::RoughPlasticPdf); return;
    case BsdfType::kMirror:
    case BsdfType::kDielectric:
    case BsdfType::kThinDielectric:
    case BsdfType::kConductor:
      for (float& v : pdf) v = 0.0f;
      return;
    case BsdfType::kBlend:
    case BsdfType::kMask:
    case BsdfType::kNull:
    case BsdfType::kTwoSided:
    case BsdfType::kNormalMap:
    case BsdfType::kBumpMap:
      break;
  }
  for (size_t i = 0; i < wi.size(); ++i) pdf[i] = Pdf(wi[i], wo[i], at[i]);
}

void Bsdf::SampleBatch(std::span<const Vec3> wi, std::span<const Vec2> u, std::span<const TexturePoint> at,
                       std::span<BsdfSample> out, std::span<uint8_t> ok) const {
  using S = BsdfSample;
  // A family whose Sample reads (bsdf, wi, u, at), over the whole span.
  auto each = [&](bool (*sample)(const Bsdf&, Vec3, Vec2, const TexturePoint&, BsdfSample*)) {
    SampleEach(*this, wi, u, at, out, ok,
               [&](size_t, Vec3 w, Vec2 ui, const TexturePoint& p, S* s) { return sample(*this, w, ui, p, s); });
  };
  switch (type) {
    case BsdfType::kDiffuse: {
      // The weights are the reflectances, looked up for the whole span first.
      thread_local std::vector<Vec3> reflectance;
      reflectance.resize(at.size());
      albedo.EvalBatch(at, reflectance);
      SampleEach(*this, wi, u, at, out, ok, [&](size_t i, Vec3 w, Vec2 ui, const TexturePoint&, S* s) {
        if (!lobes::DiffuseSampleDirection(w, ui, s)) return false;
        s->weight = reflectance[i];
        return true;
      });
      return;
    }
    case BsdfType::kMirror:
      SampleEach(*this, wi, u, at, out, ok,
                 [&](size_t, Vec3 w, Vec2, const TexturePoint&, S* s) { return lobes::MirrorSample(w, s); });
      return;
    case BsdfType::kDielectric: each(lobes::DielectricSample); return;
    case BsdfType::kMicrofacet:
      SampleEach(*this, wi, u, at, out, ok, [&](size_t, Vec3 w, Vec2 ui, const TexturePoint&, S* s) {
        return lobes::NoriMicrofacetSample(*this, w, ui, s);
      });
      return;
    case BsdfType::kRoughConductor:
      SampleEach(*this, wi, u, at, out, ok, [&](size_t, Vec3 w, Vec2 ui, const TexturePoint&, S* s) {
        return lobes::RoughConductorSample(*this, w, ui, s);
      });
      return;
    case BsdfType::kBlend:
    case BsdfType::kMask:
    case BsdfType::kNull:
    case BsdfType::kTwoSided:
    case BsdfType::kNormalMap:
    case BsdfType::kBumpMap:
      break;
    case BsdfType::kConductor:
      SampleEach(*this, wi, u, at, out, ok, [&](size_t, Vec3 w, Vec2, const TexturePoint& p, S* s) {
        return lobes::ConductorSample(*this, w, p, s);
      });
      return;
    case BsdfType::kThinDielectric: each(lobes::ThinDielectricSample); return;
    case BsdfType::kPlastic: each(lobes::PlasticSample); return;
    case BsdfType::kRoughDielectric: each(lobes::RoughDielectricSample); return;
    case BsdfType::kRoughPlastic: each(lobes::RoughPlasticSample); return;
    case BsdfType::kMitsubaRoughConductor: each(lobes::MitsubaRoughConductorSample); return;
  }
  for (size_t i = 0; i < wi.size(); ++i) ok[i] = Sample(wi[i], u[i], at[i], &out[i]) ? 1 : 0;
}

}  // namespace lanes
