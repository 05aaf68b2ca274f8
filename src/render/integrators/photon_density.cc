#include "render/integrators/photon_density.h"

#include "simd/photon_gather.h"

namespace lanes {

Vec3 GatherPhotons(const PhotonMap& map, const Bsdf& bsdf, const Frame& frame, Vec3 wi, const SurfacePoint& sp,
                   PhotonGatherScratch& scratch) {
  const float r2 = map.radius() * map.radius();
  const PhotonArrays& photons = map.arrays();
  const TexturePoint at = sp.TextureAt();
  if (bsdf.type == BsdfType::kDiffuse) {
    PhotonPowerSums sums;
    map.ForEachRunNear(sp.p, [&](uint32_t begin, uint32_t end) {
      SumPhotonPower(photons, begin, end, sp.p, frame.n, r2, &sums);
    });
    // f above and below the surface (twosided included: Eval mirrors as for any direction).
    const Vec3 up(0.0f, 0.0f, 1.0f), down(0.0f, 0.0f, -1.0f);
    return bsdf.Eval(wi, up, at) * sums.above + bsdf.Eval(wi, down, at) * sums.below;
  }
  std::vector<uint32_t>& near = scratch.near;
  near.clear();
  map.ForEachRunNear(sp.p, [&](uint32_t begin, uint32_t end) {
    const size_t had = near.size();
    near.resize(had + (end - begin));
    near.resize(had + SelectNearPhotons(photons, begin, end, sp.p, r2, near.data() + had));
  });
  const size_t n = near.size();
  scratch.wi.assign(n, wi);
  scratch.at.assign(n, at);
  scratch.wo.resize(n);
  scratch.f.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const uint32_t i = near[k];
    scratch.wo[k] = frame.ToLocal(Vec3(photons.wx[i], photons.wy[i], photons.wz[i]));
  }
  bsdf.EvalBatch(scratch.wi, scratch.wo, scratch.at, scratch.f);
  Vec3 sum(0.0f);
  for (size_t k = 0; k < n; ++k) {
    const uint32_t i = near[k];
    sum = sum + scratch.f[k] * Vec3(photons.r[i], photons.g[i], photons.b[i]);
  }
  return sum;
}

}  // namespace lanes
