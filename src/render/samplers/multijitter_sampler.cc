// Mitsuba 3's `multijitter` sampler, correlated multi-jittered sampling (Kensler 2013,
// "Correlated Multi-Jittered Sampling", Pixar technical memo 13-01). sample_count becomes
// rx·ry with ry = ⌊√count⌋ and rx = ⌈count / ry⌉, a grid as close to square as the count
// allows. A 2D draw puts one sample in each of the rx x ry cells and, within its cell, in the
// sub-cell that makes the projections on both axes stratified into rx·ry strata too; the
// shuffles of columns and rows are one permutation each (the "correlated" part), hashed from
// pixel and dimension. A 1D draw is stratified into rx·ry strata as in `stratified`.

#include <cmath>

#include "render/samplers/sample_hashing.h"
#include "render/samplers/sampler.h"

namespace lanes {
namespace {

using sampling::BelowOne;
using sampling::DimensionKey;
using sampling::PermuteIndex;

class MultijitterSampler final : public Sampler {
 public:
  MultijitterSampler(uint32_t rx, uint32_t ry, bool jitter)
      : Sampler(SamplerKind::kMultijitter, int(rx * ry), 1), rx_(rx), ry_(ry), jitter_(jitter) {}

  float Get1D(const PixelSample& s, uint32_t dim, Pcg32& rng) const override {
    return sampling::Stratified1D(s.index, uint32_t(sample_count()), DimensionKey(s.pixel_hash, dim, 1u), jitter_, rng);
  }

  Vec2 Get2D(const PixelSample& s, uint32_t dim, Pcg32& rng) const override {
    const uint32_t n = uint32_t(sample_count());
    if (s.index >= n) return IndependentPair(rng);
    const uint32_t c = PermuteIndex(s.index, n, DimensionKey(s.pixel_hash, dim, 2u));
    const uint32_t x = c % rx_, y = c / rx_;  // the cell
    // The sub-cell: column x's samples spread over the ry sub-columns, row y's over the rx
    // sub-rows, by one permutation of the columns and one of the rows.
    const uint32_t sx = PermuteIndex(x, rx_, DimensionKey(s.pixel_hash, dim, 3u));
    const uint32_t sy = PermuteIndex(y, ry_, DimensionKey(s.pixel_hash, dim, 4u));
    float jx = 0.5f, jy = 0.5f;
    if (jitter_) {
      jx = rng.NextFloat();
      jy = rng.NextFloat();
    }
    return Vec2(BelowOne((float(x) + (float(sy) + jx) / float(ry_)) / float(rx_)),
                BelowOne((float(y) + (float(sx) + jy) / float(rx_)) / float(ry_)));
  }

 private:
  uint32_t rx_, ry_;
  bool jitter_;
};

}  // namespace

std::unique_ptr<Sampler> MakeMultijitterSampler(int sample_count, bool jitter) {
  uint32_t ry = uint32_t(std::sqrt(double(sample_count)));
  while (uint64_t(ry + 1) * (ry + 1) <= uint64_t(sample_count)) ++ry;  // ⌊√count⌋ exactly
  while (uint64_t(ry) * ry > uint64_t(sample_count)) --ry;
  ry = ry < 1 ? 1 : ry;
  const uint32_t rx = (uint32_t(sample_count) + ry - 1) / ry;
  return std::make_unique<MultijitterSampler>(rx, ry, jitter);
}

}  // namespace lanes
