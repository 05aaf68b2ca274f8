// The camera-sample kernel, compiled for every Highway target (see camera_samples.h).
#pragma GCC optimize("fp-contract=off")

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/camera_samples.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "simd/camera_samples.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The low 64 bits of a * b: one instruction on AVX-512 (and plain code on the emulated
// targets), from 32-bit halves on SSE4 and AVX2.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V MulLow64(D d, V a, V b) {
#if HWY_TARGET <= HWY_AVX3 || HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
  (void)d;
  return hn::Mul(a, b);
#else
  const hn::Repartition<uint32_t, D> d32;
  const V lo = hn::MulEven(hn::BitCast(d32, a), hn::BitCast(d32, b));
  const V cross = hn::Add(hn::MulEven(hn::BitCast(d32, hn::ShiftRight<32>(a)), hn::BitCast(d32, b)),
                          hn::MulEven(hn::BitCast(d32, a), hn::BitCast(d32, hn::ShiftRight<32>(b))));
  return hn::Add(lo, hn::ShiftLeft<32>(cross));
#endif
}

// Pcg32::NextU32's output from the state before the step, in 64-bit lanes.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V PcgOutput(D d, V old) {
  const V mask32 = hn::Set(d, 0xFFFFFFFFull);
  const V xorshifted = hn::And(hn::ShiftRight<27>(hn::Xor(hn::ShiftRight<18>(old), old)), mask32);
  const V rot = hn::ShiftRight<59>(old);
  const V left = hn::And(hn::Sub(hn::Zero(d), rot), hn::Set(d, 31));
  return hn::And(hn::Or(hn::Shr(xorshifted, rot), hn::Shl(xorshifted, left)), mask32);
}

// Pcg32::NextFloat of an output: its top 24 bits times 2^-24 (exact through double).
template <class D, class V = hn::Vec<D>>
HWY_INLINE hn::Vec<hn::Rebind<float, D>> PcgFloat(D d, V output) {
  const hn::Rebind<double, D> dd;
  const hn::Rebind<float, D> df;
  const hn::RebindToSigned<D> di;
  const auto top = hn::ConvertTo(dd, hn::BitCast(di, hn::ShiftRight<8>(output)));
  return hn::Mul(hn::DemoteTo(df, top), hn::Set(df, 0x1.0p-24f));
}

void SamplesBatch(const CameraSampleRequest& q, Vec2* positions, Pcg32* rngs) {
  static_assert(sizeof(Pcg32) == 2 * sizeof(uint64_t), "a Pcg32 is {state, inc}");
  const hn::ScalableTag<uint64_t> du;
  const hn::Rebind<float, decltype(du)> df;
  using VU = hn::Vec<decltype(du)>;
  const size_t lanes = hn::Lanes(du);
  const VU multiplier = hn::Set(du, Pcg32::kMultiplier), one = hn::Set(du, 1);
  for (size_t p = 0; p < q.pixels; ++p) {
    const VU state0 = hn::Set(du, q.pixel_state[p]), pixel = hn::Set(du, q.pixel_index[p]);
    const auto x = hn::Set(df, q.x[p]), y = hn::Set(df, q.y[p]);
    Vec2* const out_positions = positions + p * q.count;
    Pcg32* const out_rngs = rngs + p * q.count;
    size_t s = 0;
    for (; s + lanes <= q.count; s += lanes) {
      // SampleRngFromMix's Pcg32(pixel_state, mix ^ pixel): inc, then one step from 0
      // (state = inc), the seed added, one more step; then the two NextFloat calls.
      const VU inc = hn::Or(hn::ShiftLeft<1>(hn::Xor(hn::LoadU(du, q.sample_mix + s), pixel)), one);
      const VU seeded = hn::Add(MulLow64(du, hn::Add(inc, state0), multiplier), inc);
      const VU second = hn::Add(MulLow64(du, seeded, multiplier), inc);
      const VU final_state = hn::Add(MulLow64(du, second, multiplier), inc);
      const auto ox = PcgFloat(du, PcgOutput(du, seeded)), oy = PcgFloat(du, PcgOutput(du, second));
      hn::StoreInterleaved2(hn::Add(x, ox), hn::Add(y, oy), df, &out_positions[s].x);
      hn::StoreInterleaved2(final_state, inc, du, reinterpret_cast<uint64_t*>(out_rngs + s));
    }
    for (; s < q.count; ++s) {  // the tail, as the scalar loop does it
      Pcg32 rng = SampleRngFromMix(q.pixel_state[p], q.pixel_index[p], q.sample_mix[s]);
      const float ox = rng.NextFloat(), oy = rng.NextFloat();
      out_positions[s] = Vec2(q.x[p] + ox, q.y[p] + oy);
      out_rngs[s] = rng;
    }
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace lanes {

HWY_EXPORT(SamplesBatch);

void GenerateCameraSamples(const CameraSampleRequest& request, Vec2* positions, Pcg32* rngs) {
  if (request.pixels == 0 || request.count == 0) return;
  HWY_DYNAMIC_DISPATCH(SamplesBatch)(request, positions, rngs);
}

}  // namespace lanes
#endif  // HWY_ONCE
