// Film splatting: one renderer tile's samples through ImageBlock::PutBatch on each SIMD target,
// so that splat changes are timed on their own instead of inside a noisy render. The samples
// come pixel-major, 32 to a pixel, as the renderer emits them, with Nori's default Gaussian
// (radius 2). Each benchmark first checks its sums against ImageBlock::Put.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/rng.h"
#include "render/camera/filter.h"
#include "render/camera/image_block.h"
#include "render/tile_grid.h"
#include "simd/simd_targets.h"

namespace lanes::bench {
namespace {

constexpr int kSamplesPerPixel = 32;
constexpr int kTileX = 3 * kTileSize, kTileY = 5 * kTileSize;  // any interior tile

struct SplatInput {
  std::vector<Vec2> positions;
  std::vector<Vec3> radiance;
};

const SplatInput& Samples() {
  static const SplatInput input = [] {
    SplatInput in;
    Pcg32 rng(17, 5);
    for (int y = 0; y < kTileSize; ++y)
      for (int x = 0; x < kTileSize; ++x)
        for (int s = 0; s < kSamplesPerPixel; ++s) {
          in.positions.emplace_back(float(kTileX + x) + rng.NextFloat(), float(kTileY + y) + rng.NextFloat());
          in.radiance.emplace_back(rng.NextFloat(), rng.NextFloat(), rng.NextFloat());
        }
    return in;
  }();
  return input;
}

bool SameSums(const ImageBlock& a, const ImageBlock& b) {
  for (int y = 0; y < a.stored_height(); ++y)
    for (int x = 0; x < a.stored_width(); ++x)
      if (std::memcmp(a.Pixel(x, y), b.Pixel(x, y), 4 * sizeof(float)) != 0) return false;
  return true;
}

void SplatTile(benchmark::State& state, const std::string& target) {
  if (!ForceSimdTarget(target)) {
    state.SkipWithError(("SIMD target " + target + " is not available").c_str());
    return;
  }
  const ReconstructionFilter filter = ReconstructionFilter::Gaussian();
  const SplatInput& in = Samples();
  {
    ImageBlock batch(kTileX, kTileY, kTileSize, kTileSize, filter);
    ImageBlock scalar(kTileX, kTileY, kTileSize, kTileSize, filter);
    batch.PutBatch(in.positions, in.radiance);
    for (size_t i = 0; i < in.positions.size(); ++i) scalar.Put(in.positions[i], in.radiance[i]);
    if (!SameSums(batch, scalar)) {
      ForceSimdTarget("auto");
      state.SkipWithError("PutBatch differs from Put");
      return;
    }
  }
  ImageBlock block(kTileX, kTileY, kTileSize, kTileSize, filter);
  for (auto _ : state) {
    block.PutBatch(in.positions, in.radiance);
    benchmark::DoNotOptimize(block.Pixel(0, 0));
  }
  ForceSimdTarget("auto");
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(in.positions.size()));  // samples
}

}  // namespace

void RegisterSplatBenchmarks() {
  for (const std::string& target : AvailableSimdTargetNames())
    benchmark::RegisterBenchmark(("Splat/gaussian/tile/simd:" + target).c_str(),
                                 [target](benchmark::State& s) { SplatTile(s, target); })
        ->Unit(benchmark::kMicrosecond);
}

}  // namespace lanes::bench
