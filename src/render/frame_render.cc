#include "render/frame_render.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <string>

#include "core/error.h"
#include "core/rng.h"
#include "render/assembly/scene.h"
#include "render/integrators/integrator.h"
#include "render/integrators/moment_integrator.h"
#include "simd/camera_samples.h"

namespace lanes {
namespace {

bool CancelRequested(const RenderOptions& options) {
  return options.cancel && options.cancel->load(std::memory_order_relaxed);
}

/// A worker thread's buffers, kept from tile to tile: fresh ones per tile would cost a page
/// fault per 4 KiB touched, which on these VMs is as slow as tracing.
struct TileWorkspace {
  RayBatch rays;
  std::vector<Pcg32> rngs;             ///< the camera kernel's generators (independent sampler)
  std::vector<SampleStream> samples;
  std::vector<Vec2> positions;
  std::vector<Vec3> radiance;
  std::vector<Vec3> albedo, normal, depth;
  std::vector<Vec2> lens;               ///< thinlens aperture samples
  std::vector<uint8_t> covered;         ///< per camera ray: it hits geometry (rgba films)
  std::vector<Vec3> alpha, moment2;     ///< per sample: (coverage, 0, 0); squared radiance
  std::vector<uint64_t> sample_mix;  ///< SampleStreamMix of the pass's sample indices
  std::vector<uint64_t> pixel_state, pixel_index;  ///< per pixel of a batch
  std::vector<float> pixel_x, pixel_y;
  HitBatch aov_hits;
  std::unique_ptr<IntegratorScratch> scratch;  ///< the integrator's own buffers, made on first use
};

/// A pass gives every pixel of a tile up to this many more samples.
constexpr int kSamplesPerPass = 32;

/// The camera's lens sample of each camera sample (thinlens), the one place a render draws
/// it: the sample stream's next two dimensions, after the pixel offset's.
void DrawLensSamples(std::span<SampleStream> streams, std::span<Vec2> lens) {
  for (size_t i = 0; i < lens.size(); ++i) lens[i] = streams[i].Next2D();
}

/// Renders one tile's samples in batches of about batch_samples and splats them into its
/// blocks. Pass by pass, each pass giving every pixel up to kSamplesPerPass more samples; in
/// a batch each pixel's samples are consecutive, so a packet's camera rays come from one
/// pixel and its frustum is narrow (primary rays trace markedly faster than in batches of a
/// few samples of many pixels). After the first pass a cancel stops
/// it between batches (a high-spp tile can take long), setting *complete to false; the
/// blocks then hold fewer samples for some pixels, which the film's weight normalisation
/// turns into a noisier but unbiased estimate, and no pixel is left without samples.
uint64_t RenderTileSamples(const Scene& scene, const RenderOptions& options, const Sampler& sampler, int spp, int x0,
                           int y0, int tw, int th, RenderedTile& blocks, TileWorkspace& workspace, bool* complete) {
  const uint64_t seed = options.seed + scene.sampler.seed;
  const bool independent = sampler.kind() == SamplerKind::kIndependent;
  const int pixels = tw * th;
  const int batch_samples = std::max(1, options.batch_samples);
  const int samples_per_pass = std::min({spp, kSamplesPerPass, batch_samples});
  const int pixels_per_batch = std::max(1, batch_samples / std::max(1, samples_per_pass));
  RayBatch& rays = workspace.rays;
  std::vector<Pcg32>& rngs = workspace.rngs;
  std::vector<SampleStream>& samples = workspace.samples;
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
      if (independent && rngs.size() < n) rngs.resize(n, Pcg32(0, 0));
      samples.resize(n);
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
      if (independent) {
        // Sample s of a pixel: SampleRngForPixel's generator, its first two floats the offset
        // within the pixel.
        GenerateCameraSamples(request, positions.data(), rngs.data());
        for (size_t i = 0; i < n; ++i) samples[i].ResetIndependent(rngs[i]);
      } else {
        // The sampler's first dimensions are the offset within the pixel; the stream goes on
        // from there. The generator is the same SampleRng, for the jitter and the fallback.
        for (int p = p0; p < p1; ++p) {
          PixelSample key;
          key.x = uint32_t(x0 + p % tw);
          key.y = uint32_t(y0 + p / tw);
          key.seed = seed;
          key.pixel_hash = workspace.pixel_state[p - p0];
          for (int s = s0; s < s1; ++s) {
            const size_t i = size_t(p - p0) * (s1 - s0) + (s - s0);
            key.index = uint32_t(s);
            Pcg32 rng = SampleRngFromMix(key.pixel_hash, workspace.pixel_index[p - p0], sample_mix[s - s0]);
            const Vec2 offset = sampler.Get2D(key, 0, rng);
            positions[i] = Vec2(float(key.x) + offset.x, float(key.y) + offset.y);
            samples[i] = SampleStream(sampler, key, rng, sampler.dimensions_per_2d());
          }
        }
      }
      if (scene.camera.needs_lens_samples()) {
        workspace.lens.resize(n);
        DrawLensSamples(std::span<SampleStream>(samples.data(), n), workspace.lens);
      }
      scene.camera.GenerateRays(positions, workspace.lens, &rays);
      TraceOptions camera_trace;
      camera_trace.coherent_run = uint32_t(s1 - s0);  // a pixel's samples, next to each other
      const std::span<SampleStream> batch_streams(samples.data(), n);
      traced += scene.integrator->Li(scene, rays, camera_trace, batch_streams, scratch, radiance);
      blocks.image->PutBatch(positions, radiance);
      if (blocks.alpha) {
        // Coverage by an any-hit trace of the camera rays: integrators keep their one output,
        // at the price of these rays, traced only for rgba films.
        std::vector<Vec3>& alpha = workspace.alpha;
        alpha.assign(n, Vec3(1.0f, 0.0f, 0.0f));
        if (!scene.lights.HasEnvironment()) {
          scene.accel->Occluded(rays, &workspace.covered, camera_trace);
          for (size_t k = 0; k < n; ++k) alpha[k].x = workspace.covered[k] ? 1.0f : 0.0f;
          traced += n;
        }
        blocks.alpha->PutBatch(positions, alpha);
      }
      if (blocks.moment2) {
        std::vector<Vec3>& m2 = workspace.moment2;
        m2.resize(n);
        for (size_t k = 0; k < n; ++k) m2[k] = radiance[k] * radiance[k];
        blocks.moment2->PutBatch(positions, m2);
      }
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

std::vector<ImageBlock*> RenderedTile::Blocks() const {
  std::vector<ImageBlock*> blocks;
  for (ImageBlock* b : {image.get(), albedo.get(), normal.get(), depth.get(), alpha.get(), moment2.get()})
    if (b) blocks.push_back(b);
  return blocks;
}

struct FrameRender::Workspaces {
  tbb::enumerable_thread_specific<TileWorkspace> per_thread;
};

namespace {

/// The scene's sampler with the options' overrides: the count asked for, the kind.
SamplerDesc RenderSampler(const Scene& scene, const RenderOptions& options) {
  SamplerDesc desc = scene.sampler;
  if (options.spp > 0) desc.sample_count = options.spp;
  if (options.sampler) desc.kind = *options.sampler;
  return desc;
}

PixelWindow CheckedWindow(const PixelWindow& crop, const FilmDesc& film, int width, int height) {
  if (crop == PixelWindow{}) return film.CropWindow(width, height);
  if (crop.x0 < 0 || crop.y0 < 0 || crop.x1 > width || crop.y1 > height || crop.empty())
    throw Error("crop window " + std::to_string(crop.x0) + "," + std::to_string(crop.y0) + "," +
                std::to_string(crop.x1) + "," + std::to_string(crop.y1) + " is not a non-empty part of the " +
                std::to_string(width) + "x" + std::to_string(height) + " frame");
  return crop;
}

}  // namespace

FrameRender::FrameRender(const Scene& scene, const RenderOptions& options)
    : scene_(scene),
      options_(options),
      sampler_(MakeSampler(RenderSampler(scene, options), SamplerFrame{scene.camera.width(), scene.camera.height()})),
      spp_(sampler_->sample_count()),
      grid_(scene.camera.width(), scene.camera.height()),
      window_(CheckedWindow(options.crop, scene.film, scene.camera.width(), scene.camera.height())),
      tiles_(grid_.TilesReaching(window_, ImageBlock::BorderFor(scene.filter))),
      image_(scene.camera.width(), scene.camera.height(), int(tiles_.size()), scene.filter),
      workspaces_(std::make_unique<Workspaces>()) {
  const int w = scene.camera.width(), h = scene.camera.height(), n = int(tiles_.size());
  if (options.aovs.albedo) albedo_ = std::make_unique<Film>(w, h, n, scene.filter);
  if (options.aovs.normal) normal_ = std::make_unique<Film>(w, h, n, scene.filter);
  if (options.aovs.depth) depth_ = std::make_unique<Film>(w, h, n, scene.filter);
  if (scene.film.pixel_format == PixelFormat::kRgba) alpha_ = std::make_unique<Film>(w, h, n, scene.filter);
  if (dynamic_cast<const MomentIntegrator*>(scene.integrator.get()))
    moment2_ = std::make_unique<Film>(w, h, n, scene.filter);
}

FrameRender::~FrameRender() = default;

RenderedTile FrameRender::EmptyTile(int i) {
  const TileRect r = Tile(i);
  RenderedTile tile;
  tile.image = image_.NewBlock(r.x0, r.y0, r.width, r.height);
  if (albedo_) tile.albedo = albedo_->NewBlock(r.x0, r.y0, r.width, r.height);
  if (normal_) tile.normal = normal_->NewBlock(r.x0, r.y0, r.width, r.height);
  if (depth_) tile.depth = depth_->NewBlock(r.x0, r.y0, r.width, r.height);
  if (alpha_) tile.alpha = alpha_->NewBlock(r.x0, r.y0, r.width, r.height);
  if (moment2_) tile.moment2 = moment2_->NewBlock(r.x0, r.y0, r.width, r.height);
  return tile;
}

RenderedTile FrameRender::RenderTile(int i) {
  RenderedTile tile = EmptyTile(i);
  // After a cancel, tiles not yet started are skipped (left black); tiles in flight stop at
  // their next batch.
  if (CancelRequested(options_)) return tile;
  const TileRect r = Tile(i);
  tile.rays = RenderTileSamples(scene_, options_, *sampler_, spp_, r.x0, r.y0, r.width, r.height, tile,
                                workspaces_->per_thread.local(), &tile.complete);
  return tile;
}

void FrameRender::Merge(int i, RenderedTile tile) {
  ++merged_tiles_;
  if (tile.complete) ++complete_tiles_;
  merged_rays_ += tile.rays;
  image_.MergeInOrder(i, std::move(tile.image));
  if (albedo_) albedo_->MergeInOrder(i, std::move(tile.albedo));
  if (normal_) normal_->MergeInOrder(i, std::move(tile.normal));
  if (depth_) depth_->MergeInOrder(i, std::move(tile.depth));
  if (alpha_) alpha_->MergeInOrder(i, std::move(tile.alpha));
  if (moment2_) moment2_->MergeInOrder(i, std::move(tile.moment2));
}

void FrameRender::Recycle(RenderedTile tile) {
  image_.Recycle(std::move(tile.image));
  if (albedo_) albedo_->Recycle(std::move(tile.albedo));
  if (normal_) normal_->Recycle(std::move(tile.normal));
  if (depth_) depth_->Recycle(std::move(tile.depth));
  if (alpha_) alpha_->Recycle(std::move(tile.alpha));
  if (moment2_) moment2_->Recycle(std::move(tile.moment2));
}

RenderResult FrameRender::Resolve(bool cancelled, double render_ms) {
  RenderResult result;
  result.width = scene_.camera.width();
  result.height = scene_.camera.height();
  result.spp = spp_;
  result.window = window_;
  result.cancelled = cancelled;
  result.tiles = tile_count();
  result.complete_tiles = complete_tiles_;
  result.rays = merged_rays_;
  result.render_ms = render_ms;
  for (Film* film : {&image_, albedo_.get(), normal_.get(), depth_.get(), alpha_.get(), moment2_.get()})
    if (film) film->MergeWhatCame();
  result.rgb = image_.Resolve(window_);
  if (albedo_) result.albedo = albedo_->Resolve(window_);
  if (normal_) result.normal = normal_->Resolve(window_);
  if (depth_) {
    const std::vector<float> rgb = depth_->Resolve(window_);
    result.depth.resize(rgb.size() / 3);
    for (size_t k = 0; k < result.depth.size(); ++k) result.depth[k] = rgb[3 * k];
  }
  if (alpha_) {
    const std::vector<float> rgb = alpha_->Resolve(window_);
    result.alpha.resize(rgb.size() / 3);
    for (size_t k = 0; k < result.alpha.size(); ++k) result.alpha[k] = rgb[3 * k];
  }
  if (moment2_) {
    result.moment2 = moment2_->Resolve(window_);
    result.moment_label = static_cast<const MomentIntegrator&>(*scene_.integrator).label();
  }
  return result;
}

}  // namespace lanes
