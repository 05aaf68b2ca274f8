// The camera-ray kernel, compiled for every Highway target (see camera_rays.h).
// Contraction off before anything is included: the rays must round exactly like the scalar
// GenerateRay's separate multiplies and adds, and every function of this file has to carry
// the same optimisation options for Highway's always-inline ops to inline.
#pragma GCC optimize("fp-contract=off")

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/camera_rays.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "simd/camera_rays.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Rays [i, i + Lanes(d)) of the batch; d is the full vector or a 1-lane tag for the tail.
template <class D>
HWY_INLINE void RaysAt(D d, const PinholeCamera& c, const float* samples, const RayArrays& out,
                       size_t i) {
  hn::Vec<D> sx, sy;
  hn::LoadInterleaved2(d, samples + 2 * i, sx, sy);
  const auto one = hn::Set(d, 1.0f), two = hn::Set(d, 2.0f), inv_cot = hn::Set(d, c.inv_cot);
  // Camera-space direction with z = 1, in GenerateRay's order of operations.
  const auto u = hn::Add(hn::Div(sx, hn::Set(d, c.width)), hn::Set(d, c.offset_x));
  const auto v = hn::Add(hn::Div(sy, hn::Set(d, c.height)), hn::Set(d, c.offset_y));
  const auto x = hn::Mul(hn::Sub(one, hn::Mul(two, u)), inv_cot);
  const auto y = hn::Div(hn::Mul(hn::Sub(one, hn::Mul(two, v)), inv_cot), hn::Set(d, c.aspect));
  const auto length = hn::Sqrt(hn::Add(hn::Add(hn::Mul(x, x), hn::Mul(y, y)), hn::Mul(one, one)));
  const auto inv_length = hn::Div(one, length);
  const auto ux = hn::Mul(x, inv_length), uy = hn::Mul(y, inv_length), uz = hn::Mul(one, inv_length);
  const float* m = c.linear;
  auto row = [&](int r) {
    return hn::Add(hn::Add(hn::Mul(hn::Set(d, m[3 * r]), ux), hn::Mul(hn::Set(d, m[3 * r + 1]), uy)),
                   hn::Mul(hn::Set(d, m[3 * r + 2]), uz));
  };
  auto wx = row(0), wy = row(1), wz = row(2);
  if (!c.rigid) {
    const auto norm = hn::Sqrt(hn::Add(hn::Add(hn::Mul(wx, wx), hn::Mul(wy, wy)), hn::Mul(wz, wz)));
    wx = hn::Div(wx, norm);
    wy = hn::Div(wy, norm);
    wz = hn::Div(wz, norm);
  }
  hn::StoreU(hn::Set(d, c.origin[0]), d, out.ox + i);
  hn::StoreU(hn::Set(d, c.origin[1]), d, out.oy + i);
  hn::StoreU(hn::Set(d, c.origin[2]), d, out.oz + i);
  hn::StoreU(wx, d, out.dx + i);
  hn::StoreU(wy, d, out.dy + i);
  hn::StoreU(wz, d, out.dz + i);
  hn::StoreU(hn::Mul(hn::Set(d, c.near_clip), length), d, out.tnear + i);
  hn::StoreU(hn::Mul(hn::Set(d, c.far_clip), length), d, out.tfar + i);
}

void RaysBatch(const PinholeCamera& camera, const Vec2* samples, size_t count, const RayArrays& out) {
  const hn::ScalableTag<float> d;
  const hn::CappedTag<float, 1> d1;
  static_assert(sizeof(Vec2) == 2 * sizeof(float), "samples are read as interleaved x, y");
  const float* xy = &samples[0].x;
  size_t i = 0;
  for (; i + hn::Lanes(d) <= count; i += hn::Lanes(d)) RaysAt(d, camera, xy, out, i);
  for (; i < count; ++i) RaysAt(d1, camera, xy, out, i);
}

}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace lanes {

HWY_EXPORT(RaysBatch);

void GeneratePinholeRays(const PinholeCamera& camera, std::span<const Vec2> samples,
                         const RayArrays& out) {
  if (samples.empty()) return;
  HWY_DYNAMIC_DISPATCH(RaysBatch)(camera, samples.data(), samples.size(), out);
}

}  // namespace lanes
#endif  // HWY_ONCE
