#pragma once
// One frame's render, tile by tile: the tiles it visits, rendering one on any thread, and the
// films that merge the tiles in grid order. Render() drives it on one process's threads; a
// distributed render drives it from tiles handed out across processes (src/distributed).

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "render/camera/film.h"
#include "render/renderer.h"
#include "render/samplers/sampler.h"
#include "render/tile_grid.h"

namespace lanes {

/// A tile's filtered sample sums: the image, and each requested AOV (null when not requested);
/// alpha holds (coverage, 0, 0) of an rgba film, moment2 the squared radiance of a moment
/// integrator's samples.
struct RenderedTile {
  std::unique_ptr<ImageBlock> image, albedo, normal, depth, alpha, moment2;
  bool complete = false;  ///< every sample of every pixel (false: stopped by a cancel, or skipped)
  uint64_t rays = 0;      ///< rays traced for it
  /// The blocks in a fixed order (image, albedo, normal, depth, alpha, moment2), the absent
  /// ones left out.
  std::vector<ImageBlock*> Blocks() const;
};

class FrameRender {
 public:
  /// Renders options.crop, or else the scene film's crop window. Throws Error when the crop
  /// does not lie in the frame.
  FrameRender(const Scene& scene, const RenderOptions& options);
  ~FrameRender();
  FrameRender(const FrameRender&) = delete;
  FrameRender& operator=(const FrameRender&) = delete;

  int spp() const { return spp_; }
  const Sampler& sampler() const { return *sampler_; }
  const PixelWindow& window() const { return window_; }
  /// Tiles this render visits (the frame's tiles reaching the window), numbered 0..count-1.
  int tile_count() const { return int(tiles_.size()); }
  TileRect Tile(int i) const { return grid_.Tile(tiles_[i]); }

  /// Renders tile i on the calling thread (any thread, tiles in any order). After a cancel it
  /// may stop early (complete false); a cancel before it starts leaves the blocks empty.
  RenderedTile RenderTile(int i);
  /// Empty blocks for tile i: to fill with a tile rendered elsewhere.
  RenderedTile EmptyTile(int i);
  /// Hands tile i to the films, once per tile; they add it in tile order. Counted below.
  void Merge(int i, RenderedTile tile);
  /// Tiles handed to Merge so far (any thread), those of them complete, and their rays.
  int merged_tiles() const { return merged_tiles_.load(); }
  int complete_tiles() const { return complete_tiles_.load(); }
  /// Takes back the blocks of a tile that went elsewhere, for later tiles to reuse.
  void Recycle(RenderedTile tile);

  /// The window's image from every tile merged so far (tiles that never came stay black), with
  /// the merged tiles' counts and rays; `cancelled` and `render_ms` are the caller's.
  RenderResult Resolve(bool cancelled, double render_ms);

 private:
  struct Workspaces;
  const Scene& scene_;
  const RenderOptions& options_;
  std::unique_ptr<Sampler> sampler_;
  int spp_;
  TileGrid grid_;
  PixelWindow window_;
  std::vector<int> tiles_;  // grid indices of the visited tiles
  Film image_;
  std::unique_ptr<Film> albedo_, normal_, depth_, alpha_, moment2_;
  std::unique_ptr<Workspaces> workspaces_;
  std::atomic<int> merged_tiles_{0}, complete_tiles_{0};
  std::atomic<uint64_t> merged_rays_{0};
};

}  // namespace lanes
