// Mitsuba 3's `ldsampler` (Mitsuba 1's default): Kollig and Keller 2002, "Efficient
// Multidimensional Sampling". sample_count becomes a square power of two (4, 16, 64, ...);
// every dimension (1D draw) or pair (2D draw) is filled with the first sample_count points of
// the same (0,2)-sequence, Sobol's first two dimensions, made independent of the other
// dimensions by a permutation of the sample order hashed from pixel and dimension, and
// randomised by random digit scrambling (an xor, hashed from the pixel). A power-of-two prefix
// of a (0,2)-sequence is a (0,m,2)-net and the xor keeps it one: in every 2D draw each
// elementary interval of area 1/count holds exactly one of the pixel's samples.

#include "render/samplers/sample_hashing.h"
#include "render/samplers/sampler.h"

namespace lanes {
namespace {

using sampling::BitsToUnit;
using sampling::DimensionKey;
using sampling::Hash32;
using sampling::PermuteIndex;
using sampling::Sobol0Bits;
using sampling::Sobol1Bits;

class LdSampler final : public Sampler {
 public:
  explicit LdSampler(int sample_count) : Sampler(SamplerKind::kLdsampler, sample_count, 1) {}

  float Get1D(const PixelSample& s, uint32_t dim, Pcg32& rng) const override {
    const uint32_t n = uint32_t(sample_count());
    if (s.index >= n) return rng.NextFloat();
    const uint32_t i = PermuteIndex(s.index, n, DimensionKey(s.pixel_hash, dim, 1u));
    return BitsToUnit(Sobol0Bits(i) ^ Hash32(s.pixel_hash ^ 0x1d0000000ull));
  }

  Vec2 Get2D(const PixelSample& s, uint32_t dim, Pcg32& rng) const override {
    const uint32_t n = uint32_t(sample_count());
    if (s.index >= n) return IndependentPair(rng);
    const uint32_t i = PermuteIndex(s.index, n, DimensionKey(s.pixel_hash, dim, 1u));
    const uint64_t scramble = MixBits(s.pixel_hash ^ 0x2d0000000ull);  // x's in the low half, y's in the high
    return Vec2(BitsToUnit(Sobol0Bits(i) ^ uint32_t(scramble)), BitsToUnit(Sobol1Bits(i) ^ uint32_t(scramble >> 32)));
  }
};

}  // namespace

std::unique_ptr<Sampler> MakeLdSampler(int sample_count) {
  // Mitsuba's rounding: the side doubles from 2 until its square reaches the count.
  int side = 2;
  while (side * side < sample_count) side *= 2;
  return std::make_unique<LdSampler>(side * side);
}

}  // namespace lanes
