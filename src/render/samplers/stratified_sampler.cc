// Mitsuba 3's `stratified` sampler: sample_count rounded up to a square r², and every
// dimension stratified on its own. Each 1D draw puts the pixel's samples in the r² strata of
// [0,1) and each 2D draw in the r x r cells of [0,1)², one sample per stratum, the samples'
// order shuffled by a permutation hashed from pixel and dimension (so dimensions are not
// correlated with each other), and jittered within the stratum by the sample's PCG32.

#include <cmath>

#include "render/samplers/sample_hashing.h"
#include "render/samplers/sampler.h"

namespace lanes {
namespace {

using sampling::BelowOne;
using sampling::DimensionKey;
using sampling::PermuteIndex;

class StratifiedSampler final : public Sampler {
 public:
  StratifiedSampler(int resolution, bool jitter)
      : Sampler(SamplerKind::kStratified, resolution * resolution, 1), resolution_(uint32_t(resolution)), jitter_(jitter) {}

  float Get1D(const PixelSample& s, uint32_t dim, Pcg32& rng) const override {
    return sampling::Stratified1D(s.index, uint32_t(sample_count()), DimensionKey(s.pixel_hash, dim, 1u), jitter_, rng);
  }

  Vec2 Get2D(const PixelSample& s, uint32_t dim, Pcg32& rng) const override {
    const uint32_t n = uint32_t(sample_count());
    if (s.index >= n) return IndependentPair(rng);  // beyond the pattern: as the PCG32 underneath
    const uint32_t p = PermuteIndex(s.index, n, DimensionKey(s.pixel_hash, dim, 1u));
    const uint32_t x = p % resolution_, y = p / resolution_;
    float jx = 0.5f, jy = 0.5f;
    if (jitter_) {
      jx = rng.NextFloat();
      jy = rng.NextFloat();
    }
    const float r = float(resolution_);
    return Vec2(BelowOne((float(x) + jx) / r), BelowOne((float(y) + jy) / r));
  }

 private:
  uint32_t resolution_;
  bool jitter_;
};

}  // namespace

std::unique_ptr<Sampler> MakeStratifiedSampler(int sample_count, bool jitter) {
  int r = 1;
  while (r * r < sample_count) ++r;
  return std::make_unique<StratifiedSampler>(r, jitter);
}

}  // namespace lanes
