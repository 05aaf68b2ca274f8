// The delta BSDFs: a perfect mirror and a smooth dielectric (Nori's, and Mitsuba 3's with its
// specular_reflectance and specular_transmittance factors).
#include "render/materials/bsdf_lobes.h"

#include <algorithm>
#include <cmath>

#include "render/materials/fresnel.h"

namespace lanes::lobes {

bool MirrorSample(Vec3 wi, BsdfSample* out) {
  if (!(wi.z > 0)) return false;
  out->wo = Vec3(-wi.x, -wi.y, wi.z);
  out->weight = Vec3(1.0f);
  out->pdf = 1.0f;
  out->delta = true;
  return true;
}

bool DielectricSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out) {
  float cos_t = 0;
  const float f = FresnelDielectric(wi.z, b.ext_ior, b.int_ior, &cos_t);
  out->delta = true;
  if (u.x < f) {
    out->wo = Vec3(-wi.x, -wi.y, wi.z);
    out->weight = b.specular_reflectance.Eval(at);
    out->pdf = f;
    out->eta = 1.0f;
    return true;
  }
  // Refraction (Snell): wo = −η wi + (η cos θi − cos θt) n with η = ηi/ηt and n on wi's side.
  const bool entering = wi.z > 0;
  const float eta_i = entering ? b.ext_ior : b.int_ior;
  const float eta_t = entering ? b.int_ior : b.ext_ior;
  const float eta = eta_i / eta_t;
  const float z = entering ? -cos_t : cos_t;
  out->wo = Vec3(-eta * wi.x, -eta * wi.y, z);
  // Radiance is compressed into the smaller solid angle of the denser medium: L scales by
  // (ηi/ηt)² (Veach 1997, "Robust Monte Carlo Methods for Light Transport Simulation", §5.2).
  out->weight = b.specular_transmittance.Eval(at) * (eta * eta);
  out->pdf = 1.0f - f;
  out->eta = eta_t / eta_i;
  return true;
}

}  // namespace lanes::lobes
