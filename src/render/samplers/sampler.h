#pragma once
// A sampler gives each pixel sample its point in [0,1)^∞, one dimension (or pair) at a time,
// computed from (pixel, sample index, dimension, seed) alone: no state carried from sample
// to sample, so a pixel's values are the same whatever the thread count, tile order or crop.
// Integrators draw through SampleStream (sample_stream.h), not through this interface.

#include <cstdint>
#include <memory>

#include "core/rng.h"
#include "core/vec.h"
#include "render/samplers/sampler_desc.h"

namespace lanes {

/// Identifies one pixel sample.
struct PixelSample {
  uint32_t x = 0, y = 0;    ///< the pixel
  uint32_t index = 0;       ///< the sample's index within the pixel
  uint64_t seed = 0;        ///< the render seed plus the sampler's seed offset
  uint64_t pixel_hash = 0;  ///< PixelRngState(seed, pixel index): the pixel's own scrambles
};

/// The frame the sampler serves (pbrt's ZSobol orders pixels along a Morton curve over it).
struct SamplerFrame {
  int width = 1, height = 1;
};

class Sampler {
 public:
  virtual ~Sampler() = default;
  SamplerKind kind() const { return kind_; }
  /// Samples per pixel: the desc's count rounded up to what the pattern needs.
  int sample_count() const { return sample_count_; }
  /// Dimensions one Get2D takes (Mitsuba's samplers count a pair as one dimension, except the
  /// orthogonal array's, whose columns are single dimensions, and pbrt's count it as two).
  uint32_t dimensions_per_2d() const { return dimensions_per_2d_; }
  /// Dimension `dim` of sample `s`, in [0, 1). rng is the sample's own PCG32 (SampleRng): the
  /// jitter within a stratum, and the values of dimensions or sample indices beyond the
  /// pattern, come from it (Mitsuba's samplers are PCG32 samplers underneath).
  virtual float Get1D(const PixelSample& s, uint32_t dim, Pcg32& rng) const = 0;
  /// Dimensions `dim` (and dim + 1 where dimensions_per_2d is 2) as a pair, in [0, 1)^2.
  virtual Vec2 Get2D(const PixelSample& s, uint32_t dim, Pcg32& rng) const = 0;

 protected:
  Sampler(SamplerKind kind, int sample_count, uint32_t dimensions_per_2d)
      : kind_(kind), sample_count_(sample_count), dimensions_per_2d_(dimensions_per_2d) {}

 private:
  SamplerKind kind_;
  int sample_count_;
  uint32_t dimensions_per_2d_;
};

/// The independent sampler's pair: two PCG32 floats, the first drawn as y and the second as x.
/// That order is the one lanes' integrators had when they wrote Vec2(rng.NextFloat(),
/// rng.NextFloat()) and GCC evaluated the arguments right to left; keeping it keeps every
/// existing render's bits.
inline Vec2 IndependentPair(Pcg32& rng) {
  const float y = rng.NextFloat();
  const float x = rng.NextFloat();
  return Vec2(x, y);
}

/// The sampler `desc` describes, for a render of `frame`. Throws Error for options out of
/// range (a count below 1, an orthogonal strength below 2).
std::unique_ptr<Sampler> MakeSampler(const SamplerDesc& desc, SamplerFrame frame);

// One per kind, in their own files; MakeSampler picks among them.
std::unique_ptr<Sampler> MakeIndependentSampler(int sample_count);
std::unique_ptr<Sampler> MakeStratifiedSampler(int sample_count, bool jitter);
std::unique_ptr<Sampler> MakeMultijitterSampler(int sample_count, bool jitter);
std::unique_ptr<Sampler> MakeOrthogonalSampler(int sample_count, int strength, bool jitter);
std::unique_ptr<Sampler> MakeLdSampler(int sample_count);
std::unique_ptr<Sampler> MakeZSobolSampler(int sample_count, SamplerFrame frame);

}  // namespace lanes
