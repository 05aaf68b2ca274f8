// pbrt-v4's ZSobolSampler (Pharr, Jakob and Humphreys, "Physically Based Rendering", 4th ed.,
// 8.7.7), after Ahmed and Wonka 2020, "Screen-Space Blue-Noise Diffusion of Monte Carlo
// Sampling Error via Hierarchical Ordering of Pixels". One Owen-scrambled Sobol (0,2)-sequence
// serves the whole image: pixel (x, y)'s samples are the points whose indices follow its
// Morton code, (morton << log2 spp) + sample. Before use each base-4 digit of that index is
// permuted, by a permutation hashed from the digits above it and the dimension, so the
// order of pixels along the curve is randomised at every level (which spreads the error as
// blue noise over the screen) while a pixel's 2^k samples stay one aligned block of the
// sequence: a (0,k,2)-net in every 2D draw. A 1D draw uses Sobol dimension 0, a 2D draw
// dimensions 0 and 1, each dimension with its own scramble seed.
//
// Why this one as lanes' low-discrepancy default rather than a progressive multi-jittered
// (0,2) sequence (Christensen, Kensler and Kilpatrick 2018): the same (0,2) stratification of
// every 2D draw and every power-of-two prefix, computed from (pixel, index, dimension, seed)
// with a few integer operations and no tables, for any sample count (no rounding); and its
// error is blue noise across pixels, which pmj02 per pixel does not give. Owen-scrambled
// Sobol (0,1) points are themselves a pmj02 sequence (Helmer, Christensen and Kensler 2021).

#include <bit>

#include "render/samplers/sample_hashing.h"
#include "render/samplers/sampler.h"

namespace lanes {
namespace {

using sampling::BitsToUnit;
using sampling::Hash32;
using sampling::OwenScramble;
using sampling::Sobol0Bits;
using sampling::Sobol1Bits;

/// x's bits at the even positions, y's at the odd ones.
uint64_t Morton2(uint32_t x, uint32_t y) {
  const auto spread = [](uint64_t v) {
    v &= 0xffffffffull;
    v = (v | (v << 16)) & 0x0000ffff0000ffffull;
    v = (v | (v << 8)) & 0x00ff00ff00ff00ffull;
    v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0full;
    v = (v | (v << 2)) & 0x3333333333333333ull;
    v = (v | (v << 1)) & 0x5555555555555555ull;
    return v;
  };
  return spread(x) | (spread(y) << 1);
}

/// The 24 permutations of {0, 1, 2, 3}, permutation k decoded from k's factorial-base
/// (Lehmer) digits: perm[k][d] is digit d's image.
struct DigitPermutations {
  uint8_t perm[24][4];
  constexpr DigitPermutations() : perm() {
    for (uint32_t k = 0; k < 24; ++k) {
      uint8_t items[4] = {0, 1, 2, 3};
      uint32_t which = k, radix = 6;
      for (int slot = 0, left = 4; slot < 4; ++slot, --left) {
        const uint32_t pick = which / radix;
        which %= radix;
        if (left > 1) radix /= uint32_t(left - 1);
        perm[k][slot] = items[pick];
        for (int m = int(pick); m + 1 < left; ++m) items[m] = items[m + 1];
      }
    }
  }
};
constexpr DigitPermutations kDigitPermutations;

class ZSobolSampler final : public Sampler {
 public:
  ZSobolSampler(int sample_count, SamplerFrame frame) : Sampler(SamplerKind::kZSobol, sample_count, 2) {
    log2_spp_ = std::bit_width(uint32_t(sample_count) - 1);  // ⌈log2 count⌉
    const uint32_t side = uint32_t(std::max(std::max(frame.width, frame.height), 1));
    const int log2_resolution = std::bit_width(side - 1);
    base4_digits_ = log2_resolution + (log2_spp_ + 1) / 2;
  }

  float Get1D(const PixelSample& s, uint32_t dim, Pcg32&) const override {
    const uint32_t i = SampleIndex(s, dim);
    return BitsToUnit(OwenScramble(Sobol0Bits(i), Hash32(s.seed ^ (uint64_t(dim) << 32 | 0x0d1u))));
  }

  Vec2 Get2D(const PixelSample& s, uint32_t dim, Pcg32&) const override {
    const uint32_t i = SampleIndex(s, dim);
    const uint64_t seeds = MixBits(s.seed ^ (uint64_t(dim) << 32 | 0x0d2u));  // x's in the low half, y's in the high
    return Vec2(BitsToUnit(OwenScramble(Sobol0Bits(i), uint32_t(seeds))),
                BitsToUnit(OwenScramble(Sobol1Bits(i), uint32_t(seeds >> 32))));
  }

 private:
  /// The sequence index of sample s for dimension dim: the Morton index with its base-4
  /// digits permuted, top down, each by a permutation hashed from the digits above it; with
  /// an odd log2 spp the last digit is a single bit, flipped by a hashed bit. The sequence is
  /// 32 bits wide, so indices alias beyond 2^32 (frames of over 2^32 / spp pixels).
  uint32_t SampleIndex(const PixelSample& s, uint32_t dim) const {
    const uint64_t morton = (Morton2(s.x, s.y) << log2_spp_) | s.index;
    const bool odd = log2_spp_ & 1;
    const uint64_t salt = MixBits(s.seed ^ (uint64_t(dim) * 0x9e3779b97f4a7c15ull));
    uint64_t index = 0;
    for (int k = base4_digits_ - 1; k >= (odd ? 1 : 0); --k) {
      const int shift = 2 * k - (odd ? 1 : 0);
      const uint32_t digit = uint32_t(morton >> shift) & 3u;
      const uint64_t higher = morton >> (shift + 2);
      const uint32_t which = uint32_t(MixBits(higher ^ salt) >> 40) % 24u;
      index |= uint64_t(kDigitPermutations.perm[which][digit]) << shift;
    }
    if (odd) index |= (morton & 1u) ^ (MixBits((morton >> 1) ^ salt) & 1u);
    return uint32_t(index);
  }

  int log2_spp_ = 0;
  int base4_digits_ = 0;
};

}  // namespace

std::unique_ptr<Sampler> MakeZSobolSampler(int sample_count, SamplerFrame frame) {
  return std::make_unique<ZSobolSampler>(sample_count, frame);
}

}  // namespace lanes
