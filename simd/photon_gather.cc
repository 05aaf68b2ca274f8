// The photon range scans, compiled for every Highway target (see photon_gather.h).
// Contraction off before anything is included: a distance must round the same in a vector
// lane as in the scalar tail (and the tests' reference), so whether a photon on the sphere's
// edge counts does not depend on where it falls in the run.
#pragma GCC optimize("fp-contract=off")
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/photon_gather.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "simd/photon_gather.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// |p − q|² of the lanes of photons [i, i + lanes).
template <class D>
HWY_INLINE hn::Vec<D> DistanceSquared(D d, const PhotonArrays& ph, size_t i, Vec3 q) {
  const auto dx = hn::Sub(hn::LoadU(d, ph.x + i), hn::Set(d, q.x));
  const auto dy = hn::Sub(hn::LoadU(d, ph.y + i), hn::Set(d, q.y));
  const auto dz = hn::Sub(hn::LoadU(d, ph.z + i), hn::Set(d, q.z));
  return hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz));
}

float SumLanes(hn::ScalableTag<float> d, hn::Vec<hn::ScalableTag<float>> v) {
  return hn::GetLane(hn::SumOfLanes(d, v));
}

void SumPower(const PhotonArrays& ph, uint32_t begin, uint32_t end, Vec3 q, Vec3 n, float radius2,
              PhotonPowerSums* sums) {
  const hn::ScalableTag<float> d;
  const size_t lanes = hn::Lanes(d);
  const auto zero = hn::Zero(d);
  auto ar = zero, ag = zero, ab = zero, br = zero, bg = zero, bb = zero;
  const auto r2 = hn::Set(d, radius2);
  const auto nx = hn::Set(d, n.x), ny = hn::Set(d, n.y), nz = hn::Set(d, n.z);
  size_t i = begin;
  auto accumulate = [&](auto near, size_t at) {
    const auto cosine = hn::Add(hn::Add(hn::Mul(hn::LoadU(d, ph.wx + at), nx), hn::Mul(hn::LoadU(d, ph.wy + at), ny)),
                                hn::Mul(hn::LoadU(d, ph.wz + at), nz));
    const auto up = hn::And(near, hn::Gt(cosine, zero));
    const auto down = hn::And(near, hn::Lt(cosine, zero));
    const auto r = hn::LoadU(d, ph.r + at), g = hn::LoadU(d, ph.g + at), b = hn::LoadU(d, ph.b + at);
    ar = hn::Add(ar, hn::IfThenElseZero(up, r));
    ag = hn::Add(ag, hn::IfThenElseZero(up, g));
    ab = hn::Add(ab, hn::IfThenElseZero(up, b));
    br = hn::Add(br, hn::IfThenElseZero(down, r));
    bg = hn::Add(bg, hn::IfThenElseZero(down, g));
    bb = hn::Add(bb, hn::IfThenElseZero(down, b));
  };
  for (; i + lanes <= end; i += lanes) {
    const auto near = hn::Le(DistanceSquared(d, ph, i, q), r2);
    if (hn::AllFalse(d, near)) continue;
    accumulate(near, i);
  }
  if (i < end) {
    // The tail: the whole vector that ends at `end`, its lanes already summed masked off;
    // a run shorter than a vector goes one photon at a time (a vector read would leave it).
    const size_t tail = end - i;
    if (end - begin >= lanes) {
      const size_t at = end - lanes;
      const auto fresh = hn::Not(hn::FirstN(d, lanes - tail));
      accumulate(hn::And(fresh, hn::Le(DistanceSquared(d, ph, at, q), r2)), at);
    } else {
      for (; i < end; ++i) {
        const float dx = ph.x[i] - q.x, dy = ph.y[i] - q.y, dz = ph.z[i] - q.z;
        if (dx * dx + dy * dy + dz * dz > radius2) continue;
        const float c = ph.wx[i] * n.x + ph.wy[i] * n.y + ph.wz[i] * n.z;
        const Vec3 p(ph.r[i], ph.g[i], ph.b[i]);
        if (c > 0) sums->above = sums->above + p;
        else if (c < 0) sums->below = sums->below + p;
      }
    }
  }
  sums->above = sums->above + Vec3(SumLanes(d, ar), SumLanes(d, ag), SumLanes(d, ab));
  sums->below = sums->below + Vec3(SumLanes(d, br), SumLanes(d, bg), SumLanes(d, bb));
}

size_t SelectNear(const PhotonArrays& ph, uint32_t begin, uint32_t end, Vec3 q, float radius2, uint32_t* out) {
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  const size_t lanes = hn::Lanes(d);
  const auto r2 = hn::Set(d, radius2);
  size_t count = 0, i = begin;
  for (; i + lanes <= end; i += lanes) {
    const auto near = hn::Le(DistanceSquared(d, ph, i, q), r2);
    if (hn::AllFalse(d, near)) continue;
    const auto index = hn::Add(hn::Iota(di, 0), hn::Set(di, int32_t(i)));
    count += hn::CompressBlendedStore(index, hn::RebindMask(di, near), di, reinterpret_cast<int32_t*>(out + count));
  }
  for (; i < end; ++i) {
    const float dx = ph.x[i] - q.x, dy = ph.y[i] - q.y, dz = ph.z[i] - q.z;
    if (dx * dx + dy * dy + dz * dz <= radius2) out[count++] = uint32_t(i);
  }
  return count;
}

}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace lanes {

HWY_EXPORT(SumPower);
HWY_EXPORT(SelectNear);

void SumPhotonPower(const PhotonArrays& photons, uint32_t begin, uint32_t end, Vec3 q, Vec3 n, float radius2,
                    PhotonPowerSums* sums) {
  if (end <= begin) return;
  HWY_DYNAMIC_DISPATCH(SumPower)(photons, begin, end, q, n, radius2, sums);
}

size_t SelectNearPhotons(const PhotonArrays& photons, uint32_t begin, uint32_t end, Vec3 q, float radius2,
                         uint32_t* out) {
  if (end <= begin) return 0;
  return HWY_DYNAMIC_DISPATCH(SelectNear)(photons, begin, end, q, radius2, out);
}

}  // namespace lanes
#endif  // HWY_ONCE
