#include "render/renderer.h"

#include <tbb/parallel_for.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <mutex>

#include "core/rng.h"
#include "core/timer.h"
#include "render/camera/film.h"
#include "render/integrators/integrator.h"
#include "render/assembly/scene.h"
#include "simd/camera_samples.h"

namespace lanes {
namespace {

/// A tile's filtered accumulators: the image, and the AOVs when requested.
struct TileBlocks {
  std::unique_ptr<ImageBlock> image, albedo, normal, depth;
};

bool CancelRequested(const RenderOptions& options) {
  return options.cancel && options.cancel->load(std::memory_order_relaxed);
}

/// A worker thread's buffers, kept from tile to tile: fresh ones per tile would cost a page
/// fault per 4 KiB touched, which on these VMs is as slow as tracing.
struct TileWorkspace {
  RayBatch rays;
  std::vector<Pcg32> rngs;
  std::vector<Vec2> positions;
  std::vector<Vec3> radiance;
  std::vector<Vec3> albedo, normal, depth;
  std::vector<uint64_t> sample_mix;  ///< SampleStreamMix of the pass's sample indices
  std::vector<uint64_t> pixel_state, pixel_index;  ///< per pixel of a batch
  std::vector<float> pixel_x, pixel_y;
  HitBatch aov_hits;
  std::unique_ptr<IntegratorScratch> scratch;  ///< the integrator's own buffers, made on first use
};

/// A pass gives every pixel of a tile up to this many more samples.
constexpr int kSamplesPerPass = 32;

/// Renders one tile's samples in batches of about batch_samples and splats them into its
/// blocks. Pass by pass, each pass giving every pixel up to kSamplesPerPass more samples; in
/// a batch each pixel's samples are consecutive, so a packet's camera rays come from one
/// pixel and its frustum is narrow (primary rays trace markedly faster than in batches of a
/// few samples of many pixels). After the first pass a cancel stops
/// it between batches (a high-spp tile can take long), setting *complete to false; the
/// blocks then hold fewer samples for some pixels, which the film's weight normalisation
/// turns into a noisier but unbiased estimate, and no pixel is left without samples.
uint64_t RenderTile(const Scene& scene, const RenderOptions& options, int spp, int x0, int y0, int tw, int th,
                    TileBlocks& blocks, TileWorkspace& workspace, bool* complete) {
  const uint64_t seed = options.seed;
  const int pixels = tw * th;
  const int batch_samples = std::max(1, options.batch_samples);
  const int samples_per_pass = std::min({spp, kSamplesPerPass, batch_samples});
  const int pixels_per_batch = std::max(1, batch_samples / std::max(1, samples_per_pass));
  RayBatch& rays = workspace.rays;
  std::vector<Pcg32>& rngs = workspace.rngs;
  std::vector<Vec2>& positions = workspace.positions;
  std::vector<Vec3>& radiance = workspace.radiance;
  std::vector<Vec3>&albedo = workspace.albedo, &normal = workspace.normal, &depth = workspace.depth;
  std::vector<uint64_t>& sample_mix = workspace.sample_mix;
  HitBatch& aov_hits = workspace.aov_hits;
  if (!workspace.scratch) workspace.scratch = scene.integrator->NewScratch();
  IntegratorScratch& scratch = *workspace.scratch;
  uint64_t traced = 0;
  *complete = true;
  // Passes cover samples [s0, s1) of every pixel, batches pixel ranges [p0, p1) of a pass.
  for (int s0 = 0; s0 < spp; s0 += samples_per_pass) {
    const int s1 = std::min(spp, s0 + samples_per_pass);
    sample_mix.resize(size_t(s1 - s0));
    for (int s = s0; s < s1; ++s) sample_mix[s - s0] = SampleStreamMix(uint64_t(s));
    for (int p0 = 0; p0 < pixels; p0 += pixels_per_batch) {
      if (s0 > 0 && CancelRequested(options)) {
        *complete = false;
        return traced;
      }
      const int p1 = std::min(pixels, p0 + pixels_per_batch);
      const size_t n = size_t(p1 - p0) * (s1 - s0);
      rays.Resize(n);
      // Pcg32 has no default state to resize with cheaply; the loop below overwrites all.
      if (rngs.size() < n) rngs.resize(n, Pcg32(0, 0));
      positions.resize(n);
      radiance.resize(n);
      CameraSampleRequest request;
      workspace.pixel_state.resize(size_t(p1 - p0));
      workspace.pixel_index.resize(size_t(p1 - p0));
      workspace.pixel_x.resize(size_t(p1 - p0));
      workspace.pixel_y.resize(size_t(p1 - p0));
      for (int p = p0; p < p1; ++p) {
        const int x = x0 + p % tw, y = y0 + p / tw;
        const uint64_t pixel = uint64_t(y) * scene.camera.width() + x;
        workspace.pixel_state[p - p0] = PixelRngState(seed, pixel);
        workspace.pixel_index[p - p0] = pixel;
        workspace.pixel_x[p - p0] = float(x);
        workspace.pixel_y[p - p0] = float(y);
      }
      request.pixel_state = workspace.pixel_state.data();
      request.pixel_index = workspace.pixel_index.data();
      request.x = workspace.pixel_x.data();
      request.y = workspace.pixel_y.data();
      request.pixels = size_t(p1 - p0);
      request.sample_mix = sample_mix.data();
      request.count = size_t(s1 - s0);
      // Sample s of a pixel: SampleRngForPixel's generator, its first two floats the offset
      // within the pixel.
      GenerateCameraSamples(request, positions.data(), rngs.data());
      scene.camera.GenerateRays(positions, &rays);
      TraceOptions camera_trace;
      camera_trace.coherent_run = uint32_t(s1 - s0);  // a pixel's samples, next to each other
      const std::span<Pcg32> batch_rngs(rngs.data(), n);
      traced += scene.integrator->Li(scene, rays, camera_trace, batch_rngs, scratch, radiance);
      blocks.image->PutBatch(positions, radiance);
      if (options.aovs.any()) {
        albedo.resize(n);
        normal.resize(n);
        depth.resize(n);
        ComputeAovs(scene, rays, camera_trace, &aov_hits, albedo, normal, depth);
        if (blocks.albedo) blocks.albedo->PutBatch(positions, albedo);
        if (blocks.normal) blocks.normal->PutBatch(positions, normal);
        if (blocks.depth) blocks.depth->PutBatch(positions, depth);
      }
    }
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
  Film film(result.width, result.height, tile_count, scene.filter);
  const AovRequest& aovs = options.aovs;
  std::unique_ptr<Film> albedo_film, normal_film, depth_film;
  if (aovs.albedo) albedo_film = std::make_unique<Film>(result.width, result.height, tile_count, scene.filter);
  if (aovs.normal) normal_film = std::make_unique<Film>(result.width, result.height, tile_count, scene.filter);
  if (aovs.depth) depth_film = std::make_unique<Film>(result.width, result.height, tile_count, scene.filter);
  std::atomic<uint64_t> rays{0};
  std::atomic<int> done{0}, complete_tiles{0};
  std::atomic<bool> cancelled{false};
  std::mutex progress_mutex;
  tbb::enumerable_thread_specific<TileWorkspace> workspaces;

  tbb::parallel_for(0, tile_count, [&](int t) {
    const int x0 = (t % tiles_x) * kTileSize, y0 = (t / tiles_x) * kTileSize;
    const int tw = std::min(kTileSize, result.width - x0), th = std::min(kTileSize, result.height - y0);
    TileBlocks blocks;
    blocks.image = film.NewBlock(x0, y0, tw, th);
    if (aovs.albedo) blocks.albedo = albedo_film->NewBlock(x0, y0, tw, th);
    if (aovs.normal) blocks.normal = normal_film->NewBlock(x0, y0, tw, th);
    if (aovs.depth) blocks.depth = depth_film->NewBlock(x0, y0, tw, th);
    // After a cancel, tiles not yet started are skipped (left black); tiles in flight stop
    // at their next batch.
    if (CancelRequested(options)) {
      cancelled = true;
    } else {
      bool complete = false;
      rays += RenderTile(scene, options, result.spp, x0, y0, tw, th, blocks, workspaces.local(), &complete);
      if (complete) ++complete_tiles;
      else cancelled = true;
    }
    film.MergeInOrder(t, std::move(blocks.image));
    if (albedo_film) albedo_film->MergeInOrder(t, std::move(blocks.albedo));
    if (normal_film) normal_film->MergeInOrder(t, std::move(blocks.normal));
    if (depth_film) depth_film->MergeInOrder(t, std::move(blocks.depth));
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
  if (albedo_film) result.albedo = albedo_film->Resolve();
  if (normal_film) result.normal = normal_film->Resolve();
  if (depth_film) {
    const std::vector<float> rgb = depth_film->Resolve();
    result.depth.resize(rgb.size() / 3);
    for (size_t i = 0; i < result.depth.size(); ++i) result.depth[i] = rgb[3 * i];
  }
  result.rays = rays;
  result.render_ms = timer.Milliseconds();
  return result;
}

}  // namespace lanes
