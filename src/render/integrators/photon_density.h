#pragma once
// The photon mapper's density estimate at a surface point: the sum of f·Φ over the photons
// within the map's radius, by the cheapest route the BSDF allows.

#include <vector>

#include "core/frame.h"
#include "core/vec.h"
#include "render/assembly/scene.h"
#include "render/integrators/photon_map.h"
#include "render/materials/bsdf.h"

namespace lanes {

/// Arrays a thread's gathers reuse (no allocation per lookup once grown).
struct PhotonGatherScratch {
  std::vector<uint32_t> near;
  std::vector<Vec3> wi, wo, f;
  std::vector<TexturePoint> at;
};

/// Σ f(wi, ωp)·Φp over the photons p within map.radius() of sp.p, with ωp in `frame` (the
/// shading frame at sp) and wi the local direction toward the viewer. A Lambertian BSDF's
/// value depends only on the side a photon arrives from, so its photons are only summed by
/// side (the vectorised SumPhotonPower); any other BSDF is evaluated for each photon within
/// the radius through Bsdf::EvalBatch. Either way it is the same estimate as a loop calling
/// Eval per photon, up to the rounding of the sums' order.
Vec3 GatherPhotons(const PhotonMap& map, const Bsdf& bsdf, const Frame& frame, Vec3 wi, const SurfacePoint& sp,
                   PhotonGatherScratch& scratch);

}  // namespace lanes
