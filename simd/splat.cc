// The splatting kernel, compiled for every Highway target (see splat.h).
// Contraction off before anything is included: the sums must round exactly like the scalar
// splat's separate multiplies and adds, and every function of this file has to carry the same
// optimisation options for Highway's always-inline ops to inline.
#pragma GCC optimize("fp-contract=off")

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/splat.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>

#include "simd/splat.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// floor/ceil the way ImageBlock::Put computes them, so footprints agree to the pixel.
HWY_INLINE int FloorToInt(float x) {
  const int i = int(x);
  return float(i) > x ? i - 1 : i;
}
HWY_INLINE int CeilToInt(float x) {
  const int i = int(x);
  return float(i) < x ? i + 1 : i;
}

HWY_INLINE float TabulatedWeight(const SplatTarget& t, float x) {
  const float ax = x < 0 ? -x : x;
  const int i = int(ax * t.table_scale);
  return i < t.table_size ? t.table[i] : 0.0f;
}

void SplatBatch(const SplatTarget& t, const Vec2* positions, const Vec3* radiance, size_t count) {
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  constexpr int kLanes = int(hn::MaxLanes(d));
  // A row's footprint is at most 16 pixels = 64 floats; aligning its start down to a whole
  // vector adds at most one vector more.
  constexpr int kMaxFloats = 64 + kLanes;
  HWY_ALIGN float wx[kMaxFloats];
  HWY_ALIGN int32_t inside[kMaxFloats];
  HWY_ALIGN float channels[4];
  const auto scale = hn::Set(d, t.table_scale);
  const auto last_entry = hn::Set(di, t.table_size - 1);
  const auto table_size = hn::Set(di, t.table_size);
  const auto lane = hn::Iota(di, 0);
  for (size_t s = 0; s < count; ++s) {
    const float px = positions[s].x - 0.5f - t.origin_x, py = positions[s].y - 0.5f - t.origin_y;
    const int xmin = std::max(0, CeilToInt(px - t.radius));
    const int xmax = std::min({t.width - 1, FloorToInt(px + t.radius), xmin + 15});
    const int ymin = std::max(0, CeilToInt(py - t.radius));
    const int ymax = std::min(t.height - 1, FloorToInt(py + t.radius));
    if (xmin > xmax || ymin > ymax) continue;
    // The footprint's floats [begin, end) within a row, covered by whole aligned vectors
    // from first on: aligned so that a splat's stores and the next splat's loads of the same
    // pixels coincide exactly (a partly overlapping load cannot take a pending store's data
    // and waits for it to retire).
    const int begin = 4 * xmin, end = 4 * (xmax + 1);
    const int first = begin / kLanes * kLanes;
    const int floats = end - first;
    // Per-lane x weights and footprint membership, the same for every row.
    for (int f = 0; f < floats; f += kLanes) {
      const auto index = hn::Add(lane, hn::Set(di, first + f));
      const auto pixel = hn::ShiftRight<2>(index);
      const auto offset = hn::Sub(hn::ConvertTo(d, pixel), hn::Set(d, px));
      const auto cell = hn::ConvertTo(di, hn::Mul(hn::Abs(offset), scale));
      const auto weight = hn::GatherIndex(d, t.table, hn::Min(cell, last_entry));
      hn::Store(hn::IfThenElseZero(hn::RebindMask(d, hn::Lt(cell, table_size)), weight), d, wx + f);
      const auto in = hn::And(hn::Gt(index, hn::Set(di, begin - 1)), hn::Lt(index, hn::Set(di, end)));
      hn::Store(hn::VecFromMask(di, in), di, inside + f);
    }
    channels[0] = radiance[s].x;
    channels[1] = radiance[s].y;
    channels[2] = radiance[s].z;
    channels[3] = 1.0f;
    // Vectors of 4 or more lanes start on a pixel, so each 128-bit block is one pixel's
    // (r, g, b, w); a 1-lane vector picks its channel per chunk below.
    const auto rgb1 = hn::LoadDup128(d, channels);
    for (int y = ymin; y <= ymax; ++y) {
      const auto wy = hn::Set(d, TabulatedWeight(t, float(y) - py));
      float* row = t.data + 4 * size_t(y) * size_t(t.pitch) + first;
      for (int f = 0; f < floats; f += kLanes) {
        const auto old = hn::Load(d, row + f);
        const auto c = kLanes >= 4 ? rgb1 : hn::Set(d, channels[(first + f) & 3]);
        const auto sum = hn::Add(old, hn::Mul(hn::Mul(hn::Load(d, wx + f), wy), c));
        const auto in = hn::MaskFromVec(hn::BitCast(d, hn::Load(di, inside + f)));
        hn::Store(hn::IfThenElse(in, sum, old), d, row + f);
      }
    }
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace lanes {

HWY_EXPORT(SplatBatch);

void SplatSamples(const SplatTarget& target, std::span<const Vec2> positions,
                  std::span<const Vec3> radiance) {
  const size_t count = std::min(positions.size(), radiance.size());
  if (count == 0) return;
  HWY_DYNAMIC_DISPATCH(SplatBatch)(target, positions.data(), radiance.data(), count);
}

}  // namespace lanes
#endif  // HWY_ONCE
