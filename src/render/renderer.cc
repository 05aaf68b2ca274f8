#include "render/renderer.h"

#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <mutex>

#include "core/rng.h"
#include "core/timer.h"
#include "render/film.h"
#include "render/integrator.h"
#include "render/scene.h"

namespace lanes {
namespace {

// Camera samples per batch: big enough to amortise per-batch work, small enough for L2.
constexpr int kBatchSamples = 4096;

bool CancelRequested(const RenderOptions& options) {
  return options.cancel && options.cancel->load(std::memory_order_relaxed);
}

/// Renders one tile's samples in batches and splats them into its block. Stops between
/// batches once a cancel is requested (a high-spp tile can take long), setting *complete to
/// false; the block then holds fewer samples per pixel, which the film's weight
/// normalisation turns into a noisier but unbiased estimate.
uint64_t RenderTile(const Scene& scene, const RenderOptions& options, int spp, int x0, int y0, int tw,
                    int th, ImageBlock& block, bool* complete) {
  const uint64_t seed = options.seed;
  const int pixels = tw * th;
  const int samples_per_batch = std::max(1, kBatchSamples / pixels);
  RayBatch rays;
  std::vector<Pcg32> rngs;
  std::vector<Vec2> positions;
  std::vector<Vec3> radiance;
  TraceScratch scratch;
  uint64_t traced = 0;
  *complete = true;
  for (int s0 = 0; s0 < spp; s0 += samples_per_batch) {
    if (s0 > 0 && CancelRequested(options)) {
      *complete = false;
      break;
    }
    const int s1 = std::min(spp, s0 + samples_per_batch);
    const size_t n = size_t(pixels) * (s1 - s0);
    rays.Resize(n);
    rngs.clear();
    positions.resize(n);
    radiance.resize(n);
    size_t k = 0;
    for (int y = y0; y < y0 + th; ++y)
      for (int x = x0; x < x0 + tw; ++x)
        for (int s = s0; s < s1; ++s, ++k) {
          Pcg32 rng = SampleRng(seed, uint64_t(y) * scene.camera.width() + x, uint64_t(s));
          const float ox = rng.NextFloat(), oy = rng.NextFloat();
          positions[k] = Vec2(float(x) + ox, float(y) + oy);
          rays.Set(k, scene.camera.GenerateRay(positions[k]));
          rngs.push_back(rng);
        }
    traced += scene.integrator->Li(scene, rays, rngs, scratch, radiance);
    for (size_t i = 0; i < n; ++i) block.Put(positions[i], radiance[i]);
  }
  return traced;
}

}  // namespace

RenderResult Render(const Scene& scene, const RenderOptions& options) {
  Timer timer;
  RenderResult result;
  result.width = scene.camera.width();
  result.height = scene.camera.height();
  result.spp = options.spp > 0 ? options.spp : scene.sample_count;
  const int tiles_x = (result.width + kTileSize - 1) / kTileSize;
  const int tiles_y = (result.height + kTileSize - 1) / kTileSize;
  const int tile_count = tiles_x * tiles_y;
  Film film(result.width, result.height, tile_count);
  std::atomic<uint64_t> rays{0};
  std::atomic<int> done{0}, complete_tiles{0};
  std::atomic<bool> cancelled{false};
  std::mutex progress_mutex;

  tbb::parallel_for(0, tile_count, [&](int t) {
    const int x0 = (t % tiles_x) * kTileSize, y0 = (t / tiles_x) * kTileSize;
    const int tw = std::min(kTileSize, result.width - x0), th = std::min(kTileSize, result.height - y0);
    auto block = std::make_unique<ImageBlock>(x0, y0, tw, th, scene.filter);
    // After a cancel, tiles not yet started are skipped (left black); tiles in flight stop
    // at their next batch.
    if (CancelRequested(options)) {
      cancelled = true;
    } else {
      bool complete = false;
      rays += RenderTile(scene, options, result.spp, x0, y0, tw, th, *block, &complete);
      if (complete) ++complete_tiles;
      else cancelled = true;
    }
    film.MergeInOrder(t, std::move(block));
    ++done;
    if (options.progress && !cancelled) {  // after a cancel, skipped tiles are not progress
      std::lock_guard<std::mutex> lock(progress_mutex);
      options.progress(double(done.load()) / tile_count);
    }
  }, tbb::simple_partitioner());

  result.cancelled = cancelled;
  result.tiles = tile_count;
  result.complete_tiles = complete_tiles;
  result.rgb = film.Resolve();
  result.rays = rays;
  result.render_ms = timer.Milliseconds();
  return result;
}

}  // namespace lanes
