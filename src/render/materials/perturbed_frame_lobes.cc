// Mitsuba 3's normalmap and bumpmap: the nested BSDF evaluated and sampled in a perturbed
// shading frame, as NormalMap::frame and BumpMap::frame define it, with their check that a
// direction lies on the same side of both frames (else the value, pdf or sample is 0).
//
// Both frames are expressed in the local coordinates of the unperturbed shading frame, and
// both orthogonalise the world-space dp/du against that local normal: Mitsuba does exactly
// this (it mixes the two spaces), and lanes follows, so an anisotropic nested lobe sees the
// same tangent as in Mitsuba. An isotropic one cannot see the tangent at all.
//
// Mitsuba's eval includes the cosine of wo in the BSDF's own frame, which here is the
// perturbed one, while lanes' integrators multiply Eval by the cosine in the unperturbed
// frame: PerturbedEval returns f·cos θ'o / cos θo so that the product is Mitsuba's f·cos θ'o
// (the two cosines have one sign, checked first). The pdf, a solid-angle density, and the
// sample weight f·cos θ'o/pdf need no such factor.
#include <cmath>

#include "render/materials/bsdf_lobes.h"

namespace lanes::lobes {
namespace {

/// What a point without differential geometry stands for: the world frame itself.
const SurfaceDifferentials kWorldFrame{};

const SurfaceDifferentials& DifferentialsAt(const TexturePoint& at) {
  return at.surface ? *at.surface : kWorldFrame;
}

/// The frame with normal n (unit) whose s is Mitsuba's Gram-Schmidt of dp_du against n.
Frame TangentFrameAbout(Vec3 n, Vec3 dp_du) {
  Frame f;
  f.n = n;
  f.s = Normalize(dp_du - n * Dot(n, dp_du));
  f.t = Cross(n, f.s);
  return f;
}

/// d/du and d/dv of the height texture's scalar value (Mitsuba's eval_1_grad). lanes'
/// bilinear bitmap is linear along u and along v inside a texel, so a central difference
/// over a hundredth of a texel is its derivative there (averaged only across a texel edge);
/// a constant has none.
Vec2 HeightGradient(const TextureParam& height, const TexturePoint& at) {
  if (!height.texture) return Vec2(0.0f, 0.0f);
  const float hu = 0.01f / float(height.texture->width()), hv = 0.01f / float(height.texture->height());
  TexturePoint p = at;
  auto value = [&](float du, float dv) {
    p.uv = Vec2(at.uv.x + du, at.uv.y + dv);
    return height.EvalFloat(p);
  };
  return Vec2((value(hu, 0) - value(-hu, 0)) / (2 * hu), (value(0, hv) - value(0, -hv)) / (2 * hv));
}

Frame NormalMapFrame(const Bsdf& b, const TexturePoint& at) {
  // Tangent space: the texture's RGB in [0, 1] maps to (2·rgb − 1), read raw (not sRGB).
  const Vec3 n = Normalize(b.map.Eval(at) * 2.0f - Vec3(1.0f));
  return TangentFrameAbout(n, DifferentialsAt(at).dp_du);
}

Frame BumpMapFrame(const Bsdf& b, const TexturePoint& at) {
  const SurfaceDifferentials& d = DifferentialsAt(at);
  const Vec2 grad = HeightGradient(b.map, at) * b.bump_scale;
  // The displaced surface p + h·n_s: its partials, with the shading normal's own change
  // neglected and their components along n_s replaced by the height's gradient.
  const Vec3 ns = d.frame.n;
  const Vec3 dp_du = d.dp_du + ns * (grad.x - Dot(ns, d.dp_du));
  const Vec3 dp_dv = d.dp_dv + ns * (grad.y - Dot(ns, d.dp_dv));
  Vec3 n = Normalize(Cross(dp_du, dp_dv));
  if (Dot(d.ng, n) < 0) n = -n;  // Mitsuba keeps it on the geometric normal's side
  return TangentFrameAbout(d.frame.ToLocal(n), d.dp_du);
}

/// at with the perturbed frame as its shading frame, for a nested BSDF that perturbs again.
struct NestedPoint {
  SurfaceDifferentials surface;
  TexturePoint at;
  NestedPoint(const TexturePoint& outer, const Frame& local) : surface(DifferentialsAt(outer)), at(outer) {
    const Frame& f = surface.frame;
    surface.frame.s = f.ToWorld(local.s);
    surface.frame.t = f.ToWorld(local.t);
    surface.frame.n = f.ToWorld(local.n);
    at.surface = &surface;
  }
  NestedPoint(const NestedPoint&) = delete;
  NestedPoint& operator=(const NestedPoint&) = delete;
};

}  // namespace

Frame PerturbedFrame(const Bsdf& b, const TexturePoint& at) {
  return b.type == BsdfType::kNormalMap ? NormalMapFrame(b, at) : BumpMapFrame(b, at);
}

Vec3 PerturbedEval(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  const Frame f = PerturbedFrame(b, at);
  const Vec3 pwo = f.ToLocal(wo);
  if (!(wo.z * pwo.z > 0)) return Vec3(0.0f);
  const NestedPoint inner(at, f);
  return b.nested[0]->Eval(f.ToLocal(wi), pwo, inner.at) * (pwo.z / wo.z);
}

float PerturbedPdf(const Bsdf& b, Vec3 wi, Vec3 wo, const TexturePoint& at) {
  const Frame f = PerturbedFrame(b, at);
  const Vec3 pwo = f.ToLocal(wo);
  if (!(wo.z * pwo.z > 0)) return 0.0f;
  const NestedPoint inner(at, f);
  return b.nested[0]->Pdf(f.ToLocal(wi), pwo, inner.at);
}

bool PerturbedSample(const Bsdf& b, Vec3 wi, Vec2 u, const TexturePoint& at, BsdfSample* out) {
  const Frame f = PerturbedFrame(b, at);
  const NestedPoint inner(at, f);
  if (!b.nested[0]->Sample(f.ToLocal(wi), u, inner.at, out) || IsBlack(out->weight)) return false;
  const Vec3 wo = f.ToWorld(out->wo);
  if (!(out->wo.z * wo.z > 0)) return false;
  out->wo = wo;
  return true;
}

}  // namespace lanes::lobes
