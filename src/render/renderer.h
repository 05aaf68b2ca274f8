#pragma once
// The tile renderer: tiles in parallel, each tile as batches of camera samples.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "render/camera/pixel_window.h"
#include "render/integrators/aov.h"
#include "render/samplers/sampler_desc.h"

namespace lanes {

struct Scene;

struct RenderOptions {
  /// Samples per pixel asked for; 0 means the scene's sampler sampleCount. The sampler rounds
  /// it up to what its pattern needs (RenderResult::spp says what was rendered).
  int spp = 0;
  uint64_t seed = 0;    ///< mixed into every sample's generator and every sampler's scrambles
  /// The sampler kind to use instead of the scene's (its count and options kept).
  std::optional<SamplerKind> sampler;
  /// Called now and then with the fraction of tiles done (from worker threads, serialised).
  std::function<void(double)> progress;
  /// When set and becomes true, tiles not started are skipped, tiles in flight stop after
  /// their current batch of samples, and the result is marked cancelled (its image is the
  /// partial render: skipped pixels black, stopped tiles with fewer samples).
  const std::atomic<bool>* cancel = nullptr;
  /// Extra passes to render beside the image.
  AovRequest aovs;
  /// Camera samples traced together (the wavefront's width). 1 makes every path a plain
  /// single-ray loop, which the path benchmark compares against.
  int batch_samples = 4096;
  /// The pixels to render and return; empty means the scene film's crop window (by default
  /// the whole frame). The crop's pixels come out
  /// bit for bit as in the whole frame's render (render/tile_grid.h).
  PixelWindow crop;
};

struct RenderResult {
  int width = 0, height = 0, spp = 0;  ///< the frame's size
  PixelWindow window;      ///< the pixels rendered: the crop, or the whole frame
  std::vector<float> rgb;  ///< linear RGB of the window's pixels, row-major, top row first
  /// The requested AOVs, laid out like rgb (depth: 1 float per pixel); empty if not requested.
  std::vector<float> albedo, normal, depth;
  /// An rgba film's alpha (coverage), 1 float per pixel; empty for rgb films.
  std::vector<float> alpha;
  /// A moment integrator's second moment of the samples (filtered Σ w·L² / Σ w), laid out
  /// like rgb, and the nested integrator's label; empty otherwise.
  std::vector<float> moment2;
  std::string moment_label;
  uint64_t rays = 0;       ///< all rays traced, camera and shadow
  double render_ms = 0;
  bool cancelled = false;
  int tiles = 0;           ///< tiles rendered for the window (all of the frame's without a crop)
  int complete_tiles = 0;  ///< tiles rendered with every sample (all of them unless cancelled)
};

/// Renders the scene (its accel must be built) on this process's threads. The image depends only
/// on the scene, spp and seed, never on the number of threads or the order tiles finish in.
/// Throws Error when the crop does not lie in the frame.
RenderResult Render(const Scene& scene, const RenderOptions& options);

}  // namespace lanes
