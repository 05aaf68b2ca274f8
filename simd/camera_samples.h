#pragma once
// Camera sample set-up for a batch of pixels: each sample's random generator and its image
// position, vectorised over a pixel's samples (64-bit lanes for the PCG state). Plain C++:
// Highway types stay inside simd/.

#include <cstddef>
#include <cstdint>

#include "core/rng.h"
#include "core/vec.h"

namespace lanes {

/// Pixels of one batch, each taking the same samples: pixel k's samples are outputs
/// [k · count, (k + 1) · count).
struct CameraSampleRequest {
  const uint64_t* pixel_state = nullptr;  ///< PixelRngState(seed, pixel index) per pixel
  const uint64_t* pixel_index = nullptr;  ///< y · width + x per pixel
  const float* x = nullptr;               ///< pixel corner x per pixel
  const float* y = nullptr;               ///< pixel corner y per pixel
  size_t pixels = 0;
  const uint64_t* sample_mix = nullptr;   ///< SampleStreamMix(sample index) per sample
  size_t count = 0;                       ///< samples per pixel
};

/// For every sample: rngs[i] = SampleRngForPixel(...) advanced past the two floats it drew,
/// and positions[i] = (x + first float, y + second float), bit for bit what the scalar loop
/// gives. One dynamic dispatch per call.
void GenerateCameraSamples(const CameraSampleRequest& request, Vec2* positions, Pcg32* rngs);

}  // namespace lanes
