// Mitsuba 3's twosided with two BSDFs: nested[0] where wi is above the surface (z > 0),
// nested[1] where it is below, seen through the mirrored directions (both z negated), as
// TwoSidedBRDF does when its two BSDFs differ; wi.z = 0 sees neither. (With one BSDF the
// assembler sets Bsdf::two_sided instead, which bsdf.cc applies.)
#include "render/materials/bsdf_lobes.h"

namespace lanes::lobes {
namespace {

Vec3 FlipZ(Vec3 v) { return Vec3(v.x, v.y, -v.z); }

}  // namespace

Vec3 TwoSidedEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  if (wi.z > 0) return b.nested[0]->Eval(wi, wo, at);
  if (wi.z < 0) return b.nested[1]->Eval(FlipZ(wi), FlipZ(wo), at);
  return Vec3(0.0f);
}

float TwoSidedPdf(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  if (wi.z > 0) return b.nested[0]->Pdf(wi, wo, at);
  if (wi.z < 0) return b.nested[1]->Pdf(FlipZ(wi), FlipZ(wo), at);
  return 0.0f;
}

bool TwoSidedSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out) {
  if (wi.z > 0) return b.nested[0]->Sample(wi, u, at, out);
  if (!(wi.z < 0)) return false;
  const bool ok = b.nested[1]->Sample(FlipZ(wi), u, at, out);
  out->wo = FlipZ(out->wo);
  return ok;
}

}  // namespace lanes::lobes
