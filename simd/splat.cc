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

HWY_INLINE int FloorToIntScalar(float x) {
  const int i = int(x);
  return float(i) > x ? i - 1 : i;
}

// The most columns and rows a footprint covers (splat.h).
constexpr int kMaxSpan = 16;

// The int32 value of integral lanes with |x| < 2^22: x + 1.5·2^23 is exact and holds x in its
// low mantissa bits. Highway's ConvertTo also saturates out-of-range lanes, four more
// operations a conversion that these never need (the splat converts 16 vectors a group).
template <class D, class V = hn::Vec<D>>
HWY_INLINE hn::Vec<hn::RebindToSigned<D>> ExactIntOf(D d, V integral) {
  const hn::RebindToSigned<D> di;
  const V magic = hn::Set(d, 0x1.8p23f);
  return hn::Sub(hn::BitCast(di, hn::Add(integral, magic)), hn::BitCast(di, magic));
}

// a >= b and a <= b for integer lanes (this Highway compares integers with Lt and Gt only).
template <class V>
HWY_INLINE auto AtLeast(V a, V b) { return hn::Not(hn::Lt(a, b)); }
template <class V>
HWY_INLINE auto AtMost(V a, V b) { return hn::Not(hn::Gt(a, b)); }

// The filter's knots, ReconstructionFilter::EvalTabulated's table: in registers on targets of
// 8 lanes or more (2 or 4 vectors per row, a lookup and a blend each), gathered from memory
// on narrower ones. A sample needs ten weights, and gathering them from a large table in
// memory was a large share of the splat's time (seen by putting constants in their place).
template <class D>
class FilterKnots {
 public:
  static constexpr int kLanes = int(hn::MaxLanes(D()));
  static constexpr bool kInRegisters = kLanes >= 8;
  static constexpr int kChunks = kInRegisters ? kSplatTableCells / kLanes : 1;

  FilterKnots(D d, const SplatTarget& t) : base_ptr_(t.base), slope_ptr_(t.slope) {
    if constexpr (kInRegisters) {
      for (int c = 0; c < kChunks; ++c) {
        base_[c] = hn::LoadU(d, t.base + c * kLanes);
        slope_[c] = hn::LoadU(d, t.slope + c * kLanes);
      }
    }
  }

  // Knot rows at `cell` (every lane in 0 .. kSplatTableCells - 1).
  template <class VI>
  HWY_INLINE void Lookup(D d, VI cell, hn::Vec<D>* base, hn::Vec<D>* slope) const {
#if HWY_TARGET == HWY_AVX3
    // AVX-512 looks up 32 cells in one instruction (vpermt2ps), not two lookups and a blend
    // (Splat/gaussian/tile measures it). Debian 12's Highway 1.0.3 has no TwoTablesLookupLanes.
    if constexpr (kLanes == 16 && kChunks == 2) {
      *base = hn::Vec<D>{_mm512_permutex2var_ps(base_[0].raw, cell.raw, base_[1].raw)};
      *slope = hn::Vec<D>{_mm512_permutex2var_ps(slope_[0].raw, cell.raw, slope_[1].raw)};
      return;
    }
#endif
    if constexpr (kInRegisters) {
      const hn::RebindToSigned<D> di;
      const auto index = hn::IndicesFromVec(d, hn::And(cell, hn::Set(di, kLanes - 1)));
      *base = hn::TableLookupLanes(base_[0], index);
      *slope = hn::TableLookupLanes(slope_[0], index);
      for (int c = 1; c < kChunks; ++c) {
        const auto upper = hn::RebindMask(d, hn::Gt(cell, hn::Set(di, c * kLanes - 1)));
        *base = hn::IfThenElse(upper, hn::TableLookupLanes(base_[c], index), *base);
        *slope = hn::IfThenElse(upper, hn::TableLookupLanes(slope_[c], index), *slope);
      }
    } else {
      *base = hn::GatherIndex(d, base_ptr_, cell);
      *slope = hn::GatherIndex(d, slope_ptr_, cell);
    }
  }

 private:
  const float* base_ptr_;
  const float* slope_ptr_;
  hn::Vec<D> base_[kChunks], slope_[kChunks];
};

// ReconstructionFilter::EvalTabulated of every lane of offset, with its float operations.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V TabulatedWeight(D d, const FilterKnots<D>& knots, float table_scale, V offset) {
  const V u = hn::Mul(hn::Abs(offset), hn::Set(d, table_scale));
  const auto inside = hn::Lt(u, hn::Set(d, float(kSplatTableCells)));  // false for NaN
  const V cell_start = hn::Floor(hn::IfThenElseZero(inside, u));  // int(u): u is not negative
  V base, slope;
  knots.Lookup(d, ExactIntOf(d, cell_start), &base, &slope);
  const V weight = hn::Add(base, hn::Mul(hn::Sub(u, cell_start), slope));
  return hn::IfThenElseZero(inside, weight);
}

// Weights of slots [0, count), slot_weight(j) for every lane, zero past count, stored as
// records of 4 a sample ([record][sample][4]) from `out`.
template <class D, class SlotWeight>
HWY_INLINE void StoreWeightRecords(D d, int count, int records, const SlotWeight& slot_weight, float* out) {
  for (int rec = 0; rec < records; ++rec) {
    hn::Vec<D> w[4];
    for (int j = 0; j < 4; ++j) w[j] = 4 * rec + j < count ? slot_weight(4 * rec + j) : hn::Zero(d);
    hn::StoreInterleaved4(w[0], w[1], w[2], w[3], d, out + 4 * hn::MaxLanes(d) * rec);
  }
}

// A kW × kW block of stored pixels, in vectors of whole (r, g, b, w) pixels per row from the
// block's first pixel on: the last vector of a row may reach past the block.
template <class D, int kW>
struct PixelBlockShape {
  static constexpr int kLanes = int(hn::MaxLanes(D()));
  static constexpr int kPixelsPerVector = kLanes / 4;
  static constexpr int kVectors = kPixelsPerVector > 0 ? (kW + kPixelsPerVector - 1) / kPixelsPerVector : 1;
  /// A row's last vector would hold one pixel (radius 2 on AVX-512: 5 pixels a row): that
  /// column goes in vectors of several rows' pixels instead (SplatRunInRegisters).
  static constexpr bool kPixelTail = kPixelsPerVector > 1 && kW % kPixelsPerVector == 1;
  static constexpr int kFullVectors = kPixelTail ? kVectors - 1 : kVectors;
  /// Whether the block's sums fit the vector registers (32 on AVX-512, else 16). AVX2's 15
  /// sums at radius 2 leave too few for the weights, which then spill, and still beat the
  /// per-sample path; SSE4's 25 do not (Splat/gaussian/tile per target).
  static constexpr bool kFitsRegisters =
      kPixelsPerVector > 0 && kW * kVectors < (kLanes >= 16 ? 32 : 16);
};

// The pixels at `p`, p + stride, ... as the 4-lane blocks of one vector, and back (vectors of
// 4 lanes or more; the scalar target has no halves and no use for them).
#if HWY_TARGET != HWY_SCALAR
template <class D>
HWY_INLINE hn::Vec<D> LoadPixelColumn(D d, const float* p, size_t stride) {
  if constexpr (hn::MaxLanes(d) == 4) {
    return hn::LoadU(d, p);
  } else {
    const hn::Half<D> dh;
    const size_t half = hn::MaxLanes(d) / 8;
    return hn::Combine(d, LoadPixelColumn(dh, p + half * stride, stride), LoadPixelColumn(dh, p, stride));
  }
}
template <class D>
HWY_INLINE void StorePixelColumn(D d, hn::Vec<D> v, float* p, size_t stride) {
  if constexpr (hn::MaxLanes(d) == 4) {
    hn::StoreU(v, d, p);
  } else {
    const hn::Half<D> dh;
    const size_t half = hn::MaxLanes(d) / 8;
    StorePixelColumn(dh, hn::LowerHalf(dh, v), p, stride);
    StorePixelColumn(dh, hn::UpperHalf(dh, v), p + half * stride, stride);
  }
}
#else
template <class D>
hn::Vec<D> LoadPixelColumn(D d, const float* p, size_t stride);
template <class D>
void StorePixelColumn(D d, hn::Vec<D> v, float* p, size_t stride);
#endif

// Samples [begin, end) of a group, all inside the kW × kW block at `at`, added to the block
// with its sums in registers: the renderer passes a pixel's samples next to each other, so a
// block is read and written once per run instead of once per sample. Each pixel still gets
// its samples' adds in order. Weights are zero off a sample's footprint, and past the block:
// the full vectors' column weights are records of 4 per sample ([record][sample][4]), a
// one-pixel tail's [sample]; row weights are [row][sample], and records of 4 rows too.
//
// A one-pixel tail column goes in vectors of whole rows' tail pixels (rows 0-3 on AVX-512),
// the rows left over in 4-lane vectors: fewer instructions and multiplies a sample than a
// 4-lane tail on every row, or whole vectors there.
template <class D, int kW>
HWY_INLINE void SplatRunInRegisters(D d, float* at, size_t row_floats, const float* column_weights,
                                    const float* tail_weights, const float* row_weights,
                                    const float* row_records, const float* rgb1, size_t begin, size_t end,
                                    const int32_t (*spread_lanes)[hn::MaxLanes(D())]) {
  using Shape = PixelBlockShape<D, kW>;
  constexpr int kLanes = Shape::kLanes;
  constexpr int kPixels = Shape::kPixelsPerVector;
  constexpr int kFull = Shape::kFullVectors;
  constexpr int kTailSlot = kFull * kPixels;  // the tail pixel's column
  constexpr int kTailGroups = Shape::kPixelTail ? kW / kPixels : 0;
  constexpr int kFirstLoneTail = kTailGroups * kPixels;
  const hn::CappedTag<float, 4> d4;
  hn::Vec<D> sums[kW][kFull > 0 ? kFull : 1];
  hn::Vec<D> tail_column[kTailGroups > 0 ? kTailGroups : 1];
  hn::Vec<decltype(d4)> tail[kW];
  float* const tail_at = at + 4 * kTailSlot;
#pragma GCC unroll 16
  for (int k = 0; k < kW; ++k) {
#pragma GCC unroll 16
    for (int v = 0; v < kFull; ++v) sums[k][v] = hn::LoadU(d, at + k * row_floats + v * kLanes);
    if constexpr (Shape::kPixelTail) {
      if (k >= kFirstLoneTail) tail[k] = hn::LoadU(d4, tail_at + k * row_floats);
    }
  }
#pragma GCC unroll 16
  for (int g = 0; g < kTailGroups; ++g) tail_column[g] = LoadPixelColumn(d, tail_at + g * kPixels * row_floats, row_floats);
  for (size_t s = begin; s < end; ++s) {
    const auto rgbw = hn::LoadDup128(d, rgb1 + 4 * s);
    hn::Vec<D> wx[kFull > 0 ? kFull : 1];
#pragma GCC unroll 16
    for (int v = 0; v < kFull; ++v) {
      const int slot = v * kPixels;
      wx[v] = hn::TableLookupLanes(hn::LoadDup128(d, column_weights + 4 * kLanes * (slot / 4) + 4 * s),
                                   hn::SetTableIndices(d, spread_lanes[slot % 4]));
    }
#pragma GCC unroll 16
    for (int k = 0; k < kW; ++k) {
      const auto wy = hn::Set(d, row_weights[kLanes * k + s]);
#pragma GCC unroll 16
      for (int v = 0; v < kFull; ++v) sums[k][v] = hn::Add(sums[k][v], hn::Mul(hn::Mul(wx[v], wy), rgbw));
    }
    if constexpr (Shape::kPixelTail) {
      const float tail_wx = tail_weights[s];
#pragma GCC unroll 16
      for (int g = 0; g < kTailGroups; ++g) {
        const int row = g * kPixels;
        const auto wy = hn::TableLookupLanes(hn::LoadDup128(d, row_records + 4 * kLanes * (row / 4) + 4 * s),
                                             hn::SetTableIndices(d, spread_lanes[row % 4]));
        tail_column[g] = hn::Add(tail_column[g], hn::Mul(hn::Mul(hn::Set(d, tail_wx), wy), rgbw));
      }
#pragma GCC unroll 16
      for (int k = kFirstLoneTail; k < kW; ++k)
        tail[k] = hn::Add(tail[k], hn::Mul(hn::Set(d4, tail_wx * row_weights[kLanes * k + s]),
                                           hn::LoadU(d4, rgb1 + 4 * s)));
    }
  }
#pragma GCC unroll 16
  for (int k = 0; k < kW; ++k) {
#pragma GCC unroll 16
    for (int v = 0; v < kFull; ++v) hn::StoreU(sums[k][v], d, at + k * row_floats + v * kLanes);
    if constexpr (Shape::kPixelTail) {
      if (k >= kFirstLoneTail) hn::StoreU(tail[k], d4, tail_at + k * row_floats);
    }
  }
#pragma GCC unroll 16
  for (int g = 0; g < kTailGroups; ++g) StorePixelColumn(d, tail_column[g], tail_at + g * kPixels * row_floats, row_floats);
}

// Two passes over each group of Lanes(d) samples. The first, with the samples in the lanes,
// finds their footprints and 1D weights and transposes them to records of 4 weights per
// sample (the table lookups are per lane: no lane recomputes another's).
// The second splats sample after sample, the weights already in memory.
//
// With kW > 0 a sample whose footprint fits the kW × kW block around its pixel adds to that
// block in registers (SplatRunInRegisters), with weights laid out over the block: zero off the
// footprint, so those pixels add ±0 and keep their bits (no sum is −0, see splat.h). Samples
// with a non-finite colour (0·∞ is NaN), or whose block leaves the buffer, splat alone.
//
// A sample splatting alone writes each footprint row as whole vectors of (r, g, b, w) pixels
// from its first pixel on. Vectors start at the footprint's first pixel, not at an aligned
// one: on AVX-512 a radius-2 row is then one vector instead of two. The next sample's
// footprint often overlaps a row just stored without coinciding with it, which costs a
// store-forwarding stall; on the renderer's batches that was still the cheaper of the
// two. The block in registers avoids both.
template <int kW>
void SplatGroups(const SplatTarget& t, const Vec2* positions, const Vec3* radiance, size_t count) {
  static_assert(sizeof(Vec2) == 2 * sizeof(float) && sizeof(Vec3) == 3 * sizeof(float),
                "samples are read as interleaved floats");
  using D = hn::ScalableTag<float>;
  const D d;
  const hn::RebindToSigned<D> di;
  constexpr int kLanes = int(hn::MaxLanes(d));
  using Shape = PixelBlockShape<D, kW == 0 ? 1 : kW>;
  constexpr bool kUseWindow = kW > 0;
  // Columns of the block's full vectors, whose weights go to records; a one-pixel tail's
  // weights are a plain row.
  constexpr int kRecordColumns = std::min(kW, Shape::kFullVectors * Shape::kPixelsPerVector);
  constexpr int kWindowRecords = kUseWindow ? std::max(1, (kRecordColumns + 3) / 4) : 1;
  // Rows whose weights SplatRunInRegisters also reads as records: those of whole vectors of
  // tail pixels.
  constexpr int kRecordRows = Shape::kPixelTail ? kW / Shape::kPixelsPerVector * Shape::kPixelsPerVector : 0;
  constexpr int kRowRecords = (kRecordRows + 3) / 4;
  // An interval of length 2r holds at most floor(2r) + 1 pixel centres. Rounding in px ± r
  // can let one more in when 2r is a hair below an integer; its weight then comes from the
  // table's last cell, and the footprint is cut there (ImageBlock::Put would keep it).
  const int span = std::min(kMaxSpan, FloorToIntScalar(2.0f * t.radius) + 1);
  // Weight slots per sample from its first pixel, in records of 4.
  const int records = (span + 3) / 4;
  // A block reaches this many pixels left and above its pixel (centres at or past its lower
  // edge minus the radius), and kW - 1 - reach right and below.
  const int reach = FloorToIntScalar(0.5f + t.radius);
  HWY_ALIGN float rgb1[4 * kLanes];
  HWY_ALIGN float wx[kMaxSpan * kLanes];  // [record][sample][4]
  HWY_ALIGN float wy[kMaxSpan * kLanes];  // [row][sample]
  HWY_ALIGN float window_wx[4 * kWindowRecords * kLanes];  // [record][sample][4]
  HWY_ALIGN float window_tail_wx[kLanes];
  HWY_ALIGN float window_wy[(kUseWindow ? kW : 1) * kLanes];  // [row][sample]
  HWY_ALIGN float window_wy_records[4 * std::max(1, kRowRecords) * kLanes];  // [record][sample][4]
  HWY_ALIGN int32_t xmin[kLanes], xmax[kLanes], ymin[kLanes], ymax[kLanes];
  HWY_ALIGN int32_t window_x[kLanes], window_y[kLanes];  // -1: the sample splats alone
  HWY_ALIGN float pad_positions[2 * kLanes];
  HWY_ALIGN float pad_radiance[3 * kLanes];
  // spread[o]: lane i takes slot o + i / 4 of a record (vectors of 4 lanes or more).
  HWY_ALIGN int32_t spread_lanes[4][kLanes];
  for (int o = 0; o < 4; ++o)
    for (int i = 0; i < kLanes; ++i) spread_lanes[o][i] = std::min(kLanes - 1, o + i / 4);
  const auto lane = hn::Iota(di, 0);
  const auto half = hn::Set(d, 0.5f), radius = hn::Set(d, t.radius);
  const auto limit = hn::Set(d, 0x1p21f);
  const auto zero = hn::Zero(di);
  const FilterKnots<D> knots(d, t);
  const size_t row_floats = 4 * size_t(t.pitch);
  for (size_t s0 = 0; s0 < count; s0 += kLanes) {
    const size_t n = std::min(size_t(kLanes), count - s0);
    const float* xy = &positions[s0].x;
    const float* rgb = &radiance[s0].x;
    if (n < size_t(kLanes)) {  // the tail, padded with samples that land nowhere
      std::fill(pad_positions, pad_positions + 2 * kLanes, -0x1p31f);
      std::fill(pad_radiance, pad_radiance + 3 * kLanes, 0.0f);
      std::copy(xy, xy + 2 * n, pad_positions);
      std::copy(rgb, rgb + 3 * n, pad_radiance);
      xy = pad_positions;
      rgb = pad_radiance;
    }
    // Pass 1, samples in the lanes.
    hn::Vec<D> x, y, r, g, b;
    hn::LoadInterleaved2(d, xy, x, y);
    hn::LoadInterleaved3(d, rgb, r, g, b);
    hn::StoreInterleaved4(r, g, b, hn::Set(d, 1.0f), d, rgb1);
    const auto px = hn::Sub(hn::Sub(x, half), hn::Set(d, t.origin_x));
    const auto py = hn::Sub(hn::Sub(y, half), hn::Set(d, t.origin_y));
    // Beyond 2^21 (or NaN) a sample lands nowhere in a block (splat.h), and the integer
    // conversions below would no longer be exact. Footprint bounds are ImageBlock::Put's,
    // exactly: the ceiling and floor of px -+ r, then the cuts.
    const auto finite = hn::RebindMask(di, hn::And(hn::Lt(hn::Abs(px), limit), hn::Lt(hn::Abs(py), limit)));
    const auto x0f = hn::Max(hn::Zero(d), hn::Ceil(hn::Sub(px, radius)));
    const auto y0f = hn::Max(hn::Zero(d), hn::Ceil(hn::Sub(py, radius)));
    const auto x0 = ExactIntOf(d, x0f), y0 = ExactIntOf(d, y0f);
    const auto x1 = hn::Min(hn::Min(hn::Set(di, t.width - 1), ExactIntOf(d, hn::Floor(hn::Add(px, radius)))),
                            hn::Add(x0, hn::Set(di, span - 1)));
    const auto y1 = hn::Min(hn::Min(hn::Set(di, t.height - 1), ExactIntOf(d, hn::Floor(hn::Add(py, radius)))),
                            hn::Add(y0, hn::Set(di, span - 1)));
    bool all_in_windows = false;
    if constexpr (kUseWindow) {
      // The block of the pixel the sample is in, and whether the footprint lies inside it.
      const auto bxf = hn::Sub(hn::Floor(hn::Add(px, half)), hn::Set(d, float(reach)));
      const auto byf = hn::Sub(hn::Floor(hn::Add(py, half)), hn::Set(d, float(reach)));
      const auto bx = ExactIntOf(d, bxf), by = ExactIntOf(d, byf);
      const auto last = hn::Set(di, kW - 1);
      const auto inside = hn::And(
          hn::And(hn::And(AtLeast(x0, bx), AtMost(x1, hn::Add(bx, last))),
                  hn::And(AtLeast(y0, by), AtMost(y1, hn::Add(by, last)))),
          hn::And(hn::And(AtLeast(bx, zero), AtMost(bx, hn::Set(di, t.width - kW))),
                  hn::And(AtLeast(by, zero), AtMost(by, hn::Set(di, t.height - kW)))));
      const auto colour_finite = hn::RebindMask(
          di, hn::And(hn::And(hn::IsFinite(r), hn::IsFinite(g)), hn::IsFinite(b)));
      const auto in_window = hn::And(hn::And(finite, colour_finite),
                                     hn::And(inside, hn::And(AtMost(x0, x1), AtMost(y0, y1))));
      all_in_windows = hn::AllTrue(di, in_window);
      hn::Store(hn::IfThenElse(in_window, bx, hn::Set(di, -1)), di, window_x);
      hn::Store(by, di, window_y);
      // Column j's weight, zero off the footprint.
      const auto column_weight = [&](int j) {
        const auto column = hn::Add(bx, hn::Set(di, j));
        const auto on = hn::RebindMask(d, hn::And(AtLeast(column, x0), AtMost(column, x1)));
        return hn::IfThenElseZero(
            on, TabulatedWeight(d, knots, t.table_scale, hn::Sub(hn::Add(bxf, hn::Set(d, float(j))), px)));
      };
      StoreWeightRecords(d, kRecordColumns, kWindowRecords, column_weight, window_wx);
      if constexpr (Shape::kPixelTail) hn::Store(column_weight(kW - 1), d, window_tail_wx);
      hn::Vec<D> row_weight[kUseWindow ? kW : 1];
      for (int k = 0; k < kW; ++k) {
        const auto row = hn::Add(by, hn::Set(di, k));
        const auto on = hn::RebindMask(d, hn::And(AtLeast(row, y0), AtMost(row, y1)));
        row_weight[k] = hn::IfThenElseZero(
            on, TabulatedWeight(d, knots, t.table_scale, hn::Sub(hn::Add(byf, hn::Set(d, float(k))), py)));
        hn::Store(row_weight[k], d, window_wy + kLanes * k);
      }
      StoreWeightRecords(d, kW, kRowRecords, [&](int k) { return row_weight[k]; }, window_wy_records);
    }
    if (!all_in_windows) {
      hn::Store(x0, di, xmin);
      hn::Store(hn::IfThenElse(finite, x1, hn::Set(di, -1)), di, xmax);  // -1: no footprint
      hn::Store(y0, di, ymin);
      hn::Store(y1, di, ymax);
      StoreWeightRecords(
          d, span, records,
          [&](int j) { return TabulatedWeight(d, knots, t.table_scale, hn::Sub(hn::Add(x0f, hn::Set(d, float(j))), px)); },
          wx);
      for (int k = 0; k < span; ++k)
        hn::Store(TabulatedWeight(d, knots, t.table_scale, hn::Sub(hn::Add(y0f, hn::Set(d, float(k))), py)), d, wy + kLanes * k);
    }
    // Pass 2, sample by sample.
    for (size_t s = 0; s < n; ++s) {
      if constexpr (kUseWindow) {
        if (window_x[s] >= 0) {
          size_t run_end = s + 1;
          while (run_end < n && window_x[run_end] == window_x[s] && window_y[run_end] == window_y[s]) ++run_end;
          float* const at = t.data + row_floats * size_t(window_y[s]) + 4 * size_t(window_x[s]);
          SplatRunInRegisters<D, kW>(d, at, row_floats, window_wx, window_tail_wx, window_wy, window_wy_records,
                                     rgb1, s, run_end, spread_lanes);
          s = run_end - 1;
          continue;
        }
      }
      if (xmax[s] < xmin[s] || ymax[s] < ymin[s]) continue;
      const int begin = 4 * xmin[s], end = 4 * (xmax[s] + 1);
      const auto rgbw = hn::LoadDup128(d, rgb1 + 4 * s);
      float* const rows = t.data + row_floats * size_t(ymin[s]);
      const int rows_count = ymax[s] - ymin[s] + 1;
      // Vector by vector, then row by row: each pixel still gets one add per sample, in order.
      for (int f = begin; f < end; f += kLanes) {
        const int slot = (f - begin) / 4;
        const float* record = wx + 4 * kLanes * (slot / 4) + 4 * s;
        hn::Vec<D> wxv, c;
        if constexpr (kLanes >= 4) {
          wxv = hn::TableLookupLanes(hn::LoadDup128(d, record),
                                     hn::SetTableIndices(d, spread_lanes[slot % 4]));
          c = rgbw;
        } else {
          wxv = hn::Set(d, record[slot % 4]);
          c = hn::Set(d, rgb1[4 * s + (f & 3)]);
        }
        const auto index = hn::Add(lane, hn::Set(di, f));
        const auto in = hn::RebindMask(
            d, hn::And(hn::Gt(index, hn::Set(di, begin - 1)), hn::Lt(index, hn::Set(di, end))));
        float* row = rows + f;
        for (int k = 0; k < rows_count; ++k, row += row_floats) {
          const auto old = hn::LoadU(d, row);  // may reach past the row: see splat.h
          const auto sum = hn::Add(old, hn::Mul(hn::Mul(wxv, hn::Set(d, wy[kLanes * k + s])), c));
          hn::StoreU(hn::IfThenElse(in, sum, old), d, row);
        }
      }
    }
  }
}

// The block side for radius r: the footprints of a pixel's samples (centres within r of a
// point in [i − 0.5, i + 0.5)) span floor(0.5 + r) pixels left of i and ceil(0.5 + r) − 1
// right of it.
HWY_INLINE int WindowSide(float radius) {
  const int left = FloorToIntScalar(0.5f + radius);
  const int right = -FloorToIntScalar(-(0.5f + radius)) - 1;
  return left + right + 1;
}

template <int kW>
bool SplatWithWindow(const SplatTarget& t, const Vec2* positions, const Vec3* radiance, size_t count) {
  using Shape = PixelBlockShape<hn::ScalableTag<float>, kW>;
  if constexpr (!Shape::kFitsRegisters) {
    return false;
  } else {
    // Rows of the block, as whole vectors, must not reach the next row's part of the block.
    if (t.pitch < Shape::kVectors * Shape::kPixelsPerVector) return false;
    SplatGroups<kW>(t, positions, radiance, count);
    return true;
  }
}

void SplatBatch(const SplatTarget& t, const Vec2* positions, const Vec3* radiance, size_t count) {
  bool done = false;
  switch (WindowSide(t.radius)) {
    case 2: done = SplatWithWindow<2>(t, positions, radiance, count); break;
    case 3: done = SplatWithWindow<3>(t, positions, radiance, count); break;
    case 4: done = SplatWithWindow<4>(t, positions, radiance, count); break;
    case 5: done = SplatWithWindow<5>(t, positions, radiance, count); break;
    case 6: done = SplatWithWindow<6>(t, positions, radiance, count); break;
    case 7: done = SplatWithWindow<7>(t, positions, radiance, count); break;
    case 8: done = SplatWithWindow<8>(t, positions, radiance, count); break;
    default: break;
  }
  if (!done) SplatGroups<0>(t, positions, radiance, count);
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
