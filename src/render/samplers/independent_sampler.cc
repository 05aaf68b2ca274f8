// Nori's and Mitsuba 3's `independent` sampler: every dimension a fresh PCG32 float.

#include "render/samplers/sampler.h"

namespace lanes {
namespace {

class IndependentSampler final : public Sampler {
 public:
  explicit IndependentSampler(int sample_count) : Sampler(SamplerKind::kIndependent, sample_count, 1) {}
  float Get1D(const PixelSample&, uint32_t, Pcg32& rng) const override { return rng.NextFloat(); }
  Vec2 Get2D(const PixelSample&, uint32_t, Pcg32& rng) const override { return IndependentPair(rng); }
};

}  // namespace

std::unique_ptr<Sampler> MakeIndependentSampler(int sample_count) {
  return std::make_unique<IndependentSampler>(sample_count);
}

}  // namespace lanes
