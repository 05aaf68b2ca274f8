#pragma once
// One pixel sample's stream of dimensions, the value integrators draw their random numbers
// from: Next1D and Next2D take the next dimension (or pair) of the sample's point. Under the
// independent sampler it is the sample's PCG32 and nothing else (the same floats, in the same
// order, as before samplers existed); under another sampler it indexes that sampler's
// dimensions, the camera having taken the first for the position in the pixel.

#include <cstdint>

#include "core/rng.h"
#include "core/vec.h"
#include "render/samplers/sampler.h"

namespace lanes {

class SampleStream {
 public:
  SampleStream() = default;
  /// The independent sampler's stream: rng's floats.
  explicit SampleStream(const Pcg32& rng) : rng_(rng) {}
  /// Sample s of `sampler` from dimension `first_dimension` on; rng is the sample's SampleRng.
  SampleStream(const Sampler& sampler, const PixelSample& s, const Pcg32& rng, uint32_t first_dimension)
      : rng_(rng), sampler_(&sampler), sample_(s), dimension_(first_dimension) {}

  /// Makes this the independent sampler's stream of rng, writing only what that stream reads
  /// (the renderer refills a batch of them per pass).
  void ResetIndependent(const Pcg32& rng) {
    rng_ = rng;
    sampler_ = nullptr;
  }

  /// The next dimension, in [0, 1).
  float Next1D() {
    if (!sampler_) return rng_.NextFloat();
    return sampler_->Get1D(sample_, dimension_++, rng_);
  }

  /// The next pair of dimensions, in [0, 1)^2.
  Vec2 Next2D() {
    if (!sampler_) return IndependentPair(rng_);
    const Vec2 u = sampler_->Get2D(sample_, dimension_, rng_);
    dimension_ += sampler_->dimensions_per_2d();
    return u;
  }

 private:
  Pcg32 rng_{0, 0};
  const Sampler* sampler_ = nullptr;  ///< null: independent
  PixelSample sample_;
  uint32_t dimension_ = 0;
};

}  // namespace lanes
