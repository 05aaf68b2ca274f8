// The Lambertian BSDF, its reflectance constant or textured.
#include "core/warp.h"
#include "render/materials/bsdf_lobes.h"
#include "render/materials/texture.h"

namespace lanes::lobes {

Vec3 DiffuseReflectance(const Bsdf& b, const TexturePoint& at) {
  return b.albedo.Eval(at);
}

Vec3 DiffuseEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  if (!(wi.z > 0 && wo.z > 0)) return Vec3(0.0f);
  return DiffuseReflectance(b, at) * kInvPi;
}

float DiffusePdf(Vec3 wi, Vec3 wo) {
  if (!(wi.z > 0 && wo.z > 0)) return 0.0f;
  return wo.z * kInvPi;
}

bool DiffuseSampleDirection(Vec3 wi, Vec2 u, BsdfSample* out) {
  if (!(wi.z > 0)) return false;
  out->wo = SquareToCosineHemisphere(u);
  out->pdf = CosineHemispherePdf(out->wo);
  return out->wo.z > 0;
}

bool DiffuseSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out) {
  if (!DiffuseSampleDirection(wi, u, out)) return false;
  // f·cos/pdf = (albedo/π)·cos/(cos/π).
  out->weight = DiffuseReflectance(b, at);
  return true;
}

}  // namespace lanes::lobes
