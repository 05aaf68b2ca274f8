// Mitsuba 3's mask and null: a pass-through lobe that continues the ray unchanged
// (wo = −wi, a delta of weight 1, flagged BSDFFlags::Null there, `delta` here).
//
// mask (opacity o, clamped to [0, 1]): f = o·f_nested, pdf = o·pdf_nested. A sample takes
// the nested BSDF when u.x < o (u.x rescaled to u.x/o) and reports the nested sample as it
// is (Mitsuba's MaskBSDF::sample does not scale its pdf by o); else the pass-through, weight
// 1, pdf 1 − o. null: only the pass-through, pdf 1.
#include <algorithm>

#include "render/materials/bsdf_lobes.h"

namespace lanes::lobes {
namespace {

void PassThrough(Vec3 wi, float pdf, BsdfSample* out) {
  out->wo = -wi;
  out->weight = Vec3(1.0f);
  out->pdf = pdf;
  out->eta = 1.0f;
  out->delta = true;
}

}  // namespace

Vec3 MaskEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  return b.nested[0]->Eval(wi, wo, at) * ClampedWeight(b, at);
}

float MaskPdf(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  return b.nested[0]->Pdf(wi, wo, at) * ClampedWeight(b, at);
}

bool MaskSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out) {
  const float opacity = ClampedWeight(b, at);
  if (u.x < opacity) {
    u.x = std::min(u.x / opacity, kOneMinusEpsilon);
    return b.nested[0]->Sample(wi, u, at, out);
  }
  PassThrough(wi, 1.0f - opacity, out);
  return true;
}

bool NullSample(Vec3 wi, BsdfSample* out) {
  PassThrough(wi, 1.0f, out);
  return true;
}

}  // namespace lanes::lobes
