// Mitsuba 3's thindielectric: a pane so thin that light leaves it undeflected. Its two
// interfaces' infinitely many internal bounces sum in closed form: with R the Fresnel
// reflectance of one interface, R + T²R(1 + R² + R⁴ + ...) = R + (1 − R)²R/(1 − R²) = 2R/(1 + R)
// is reflected and the rest, 1 − 2R/(1 + R) = (1 − R)/(1 + R), goes straight through
// (Mitsuba 3's documented definition, src/bsdfs/thindielectric.cpp).
#include "render/materials/bsdf_lobes.h"

#include <cmath>

#include "render/materials/relative_fresnel.h"

namespace lanes::lobes {

bool ThinDielectricSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out) {
  // Both faces see the same pair of interfaces, so only |cos θi| matters.
  const float r1 = FresnelRelativeR(std::fabs(wi.z), b.int_ior / b.ext_ior);
  const float r = r1 * 2.0f / (1.0f + r1);
  out->delta = true;
  out->eta = 1.0f;
  // Mitsuba picks reflection for u <= R; u < R never picks a lobe of probability 0.
  if (u.x < r) {
    out->wo = Vec3(-wi.x, -wi.y, wi.z);
    out->weight = b.specular_reflectance.Eval(at);
    out->pdf = r;
    return true;
  }
  out->wo = -wi;
  out->weight = b.specular_transmittance.Eval(at);
  out->pdf = 1.0f - r;
  return true;
}

}  // namespace lanes::lobes
