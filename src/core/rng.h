#pragma once
// PCG32 (O'Neill 2014, "PCG: A Family of Simple Fast Space-Efficient Statistically Good
// Algorithms for Random Number Generation"), the generator Nori uses too.

#include <cstdint>

namespace lanes {

/// A PCG-XSH-RR 64/32 generator. Seeding by (state, stream) lets every pixel sample own
/// an independent sequence, which is what makes images independent of the thread count.
class Pcg32 {
 public:
  static constexpr uint64_t kMultiplier = 6364136223846793005ULL;

  Pcg32(uint64_t init_state, uint64_t stream) {
    inc_ = (stream << 1u) | 1u;
    state_ = 0;
    NextU32();
    state_ += init_state;
    NextU32();
  }

  uint32_t NextU32() {
    uint64_t old = state_;
    state_ = old * kMultiplier + inc_;
    uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31));
  }

  /// Uniform in [0, 1): the top 24 bits, so the result is exact and never rounds up to 1.
  float NextFloat() { return float(NextU32() >> 8) * 0x1.0p-24f; }

 private:
  // Exactly these two words, in this order: simd/camera_samples.cc writes generators whole.
  uint64_t state_;
  uint64_t inc_;
};

/// SplitMix64 finaliser: spreads (seed, pixel, sample) into well-mixed generator seeds.
inline uint64_t MixBits(uint64_t v) {
  v += 0x9E3779B97F4A7C15ULL;
  v = (v ^ (v >> 30)) * 0xBF58476D1CE4E5B9ULL;
  v = (v ^ (v >> 27)) * 0x94D049BB133111EBULL;
  return v ^ (v >> 31);
}

/// The part of SampleRng's seeding that depends only on the pixel, for loops over a
/// pixel's samples.
inline uint64_t PixelRngState(uint64_t seed, uint64_t pixel_index) {
  return MixBits(seed ^ MixBits(pixel_index));
}

/// The part of SampleRng's seeding that depends only on the sample index, for loops over
/// many pixels' samples.
inline uint64_t SampleStreamMix(uint64_t sample_index) { return MixBits(sample_index); }

/// SampleRngForPixel given sample_mix = SampleStreamMix(sample_index) (simd/camera_samples.cc
/// computes the same seeding in vector lanes).
inline Pcg32 SampleRngFromMix(uint64_t pixel_state, uint64_t pixel_index, uint64_t sample_mix) {
  return Pcg32(pixel_state, sample_mix ^ pixel_index);
}

/// SampleRng(seed, pixel_index, sample_index) given pixel_state = PixelRngState(seed, pixel_index).
inline Pcg32 SampleRngForPixel(uint64_t pixel_state, uint64_t pixel_index, uint64_t sample_index) {
  return SampleRngFromMix(pixel_state, pixel_index, SampleStreamMix(sample_index));
}

/// The generator for one sample of one pixel under a user seed.
inline Pcg32 SampleRng(uint64_t seed, uint64_t pixel_index, uint64_t sample_index) {
  return SampleRngForPixel(PixelRngState(seed, pixel_index), pixel_index, sample_index);
}

}  // namespace lanes
