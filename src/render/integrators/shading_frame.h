#pragma once
// The frame a BSDF is shaded in at a surface point, one definition for every integrator.
//
// lanes has always shaded in Frame(ns), whose rotation about ns is arbitrary; an isotropic
// BSDF cannot see that rotation, so every such BSDF keeps it and existing renders stay
// bit-identical. A BSDF that NeedsTangentFrame (normalmap, bumpmap, anisotropic lobes) gets
// Mitsuba 3's sh_frame instead: s along dp/du made orthogonal to ns (Gram-Schmidt), t = ns × s
// (SurfaceInteraction::initialize_sh_frame). Such a BSDF also sees the surface's differential
// geometry (TexturePoint::surface), from which normalmap and bumpmap perturb the frame inside
// the BSDF, as Mitsuba's do: that keeps them composable (a blend of a bump-mapped and a plain
// BSDF, a mask over a normal-mapped one) and keeps Mitsuba's same-side checks against the
// unperturbed frame, which a perturbation here, outside the BSDF, would lose.

#include "core/frame.h"
#include "render/assembly/scene.h"
#include "render/materials/bsdf.h"

namespace lanes {

/// Mitsuba's sh_frame about unit normal ns: s = normalize(dp_du − ns (ns · dp_du)), t = ns × s;
/// Frame(ns)'s axes where dp_du is 0 or along ns.
inline Frame TangentFrame(Vec3 ns, Vec3 dp_du) {
  const Vec3 s = dp_du - ns * Dot(ns, dp_du);
  const float len = Length(s);
  if (!(len > 0) || !std::isfinite(len)) return Frame(ns);
  Frame f;
  f.n = ns;
  f.s = s / len;
  f.t = Cross(ns, f.s);
  return f;
}

/// The shading frame bsdf uses at sp: TangentFrame(sp.ns, sp.dp_du) if it NeedsTangentFrame,
/// else Frame(sp.ns).
inline Frame ShadingFrame(const Bsdf& bsdf, const SurfacePoint& sp) {
  return bsdf.NeedsTangentFrame() ? TangentFrame(sp.ns, sp.dp_du) : Frame(sp.ns);
}

/// How a BSDF is shaded at a surface point: its frame, and where its textures are looked up,
/// with the differential geometry when it NeedsTangentFrame. Not copyable: `at` points into it.
struct BsdfShading {
  Frame frame;
  SurfaceDifferentials surface;
  TexturePoint at;

  BsdfShading(const Bsdf& bsdf, const SurfacePoint& sp) : at(sp.TextureAt()) {
    if (bsdf.NeedsTangentFrame()) {
      frame = TangentFrame(sp.ns, sp.dp_du);
      surface = SurfaceDifferentials{sp.dp_du, sp.dp_dv, sp.ng, frame};
      at.surface = &surface;
    } else {
      frame = Frame(sp.ns);
    }
  }
  BsdfShading(const BsdfShading&) = delete;
  BsdfShading& operator=(const BsdfShading&) = delete;
};

}  // namespace lanes
