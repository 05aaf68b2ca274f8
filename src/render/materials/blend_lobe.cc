// Mitsuba 3's blendbsdf: f = (1 − w)·f0 + w·f1, the pdf likewise. A sample picks nested[1]
// when u.x <= w and reports that BSDF's own sample (its weight and pdf alone), as Mitsuba's
// BlendBSDF::sample does. Alone that estimator is unbiased; in the path integrator's MIS the
// BSDF-sampled hit is then weighed by the chosen lobe's pdf while the emitter sample is
// weighed against Pdf (the mixture), so the two weights need not sum to 1. That is what
// Mitsuba renders, and the reference images are Mitsuba's, so lanes keeps it (mask likewise).
#include <algorithm>

#include "render/materials/bsdf_lobes.h"

namespace lanes::lobes {

float ClampedWeight(const Bsdf& b, const TexturePoint& at) {
  return std::clamp(b.weight.EvalFloat(at), 0.0f, 1.0f);
}

Vec3 BlendEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  const float w = ClampedWeight(b, at);
  return b.nested[0]->Eval(wi, wo, at) * (1.0f - w) + b.nested[1]->Eval(wi, wo, at) * w;
}

float BlendPdf(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  const float w = ClampedWeight(b, at);
  return b.nested[0]->Pdf(wi, wo, at) * (1.0f - w) + b.nested[1]->Pdf(wi, wo, at) * w;
}

bool BlendSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out) {
  const float w = ClampedWeight(b, at);
  // Mitsuba: nested[0] when u > w, sample rescaled to (u − w)/(1 − w); else u/w. At w = 0 a
  // u of exactly 0 would divide 0 by 0 there; it goes to nested[0] here.
  if (u.x > w || !(w > 0)) {
    u.x = std::min((u.x - w) / (1.0f - w), kOneMinusEpsilon);
    return b.nested[0]->Sample(wi, u, at, out);
  }
  u.x = std::min(u.x / w, kOneMinusEpsilon);
  return b.nested[1]->Sample(wi, u, at, out);
}

}  // namespace lanes::lobes
