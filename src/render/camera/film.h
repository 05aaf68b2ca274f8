#pragma once
// The whole image: tile blocks are merged into it in a fixed order for determinism.

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "core/huge_pages.h"
#include "render/camera/image_block.h"
#include "render/camera/pixel_window.h"

namespace lanes {

/// Upper bound on the bytes a render of a width x height image holds for the image itself:
/// the film's sums, the tile blocks waiting to merge in order (at worst all of them, with the
/// widest filter border), the resolved RGB, and the PNG encoder's 8-bit copy.
uint64_t RenderImageBytes(int width, int height);

/// Float RGB film. Blocks may finish in any order on any thread; MergeInOrder adds them in
/// their index order, so floating-point sums (and the image) do not depend on scheduling.
class Film {
 public:
  /// Blocks come from NewBlock and splat through `filter`, which must outlive the film.
  Film(int width, int height, int block_count, const ReconstructionFilter& filter);

  int width() const { return width_; }
  int height() const { return height_; }

  /// An empty block for the tile at (x0, y0) of width x height: a merged block's storage when
  /// one is free, so a render touches fresh memory only for the blocks in flight.
  std::unique_ptr<ImageBlock> NewBlock(int x0, int y0, int width, int height);

  /// Hands over block `index`; it and any later blocks already handed over are merged once
  /// every block before them has been.
  void MergeInOrder(int index, std::unique_ptr<ImageBlock> block);
  /// Merges, still in index order, every block handed over and not yet merged, passing over
  /// the indices that never came (an interrupted render's missing tiles).
  void MergeWhatCame();
  /// Takes back a block without merging it (its tile went to another process's film).
  void Recycle(std::unique_ptr<ImageBlock> block);

  /// The normalised image, RGB interleaved, row-major, top row first (Σ w·L / Σ w; 0 where Σ w = 0).
  std::vector<float> Resolve() const;
  /// The same for the pixels of `window` alone (which must lie in the frame).
  std::vector<float> Resolve(const PixelWindow& window) const;

 private:
  void Accumulate(const ImageBlock& block);

  int width_, height_;
  const ReconstructionFilter* filter_;  // every block's, so a reused block keeps the right one
  HugePageVector<float> sums_;  // r, g, b, weight per pixel; allocated by the first merge
  std::mutex mutex_;
  std::vector<std::unique_ptr<ImageBlock>> pending_;
  std::vector<std::unique_ptr<ImageBlock>> free_;  // merged blocks, for NewBlock to reuse
  int next_ = 0;
};

}  // namespace lanes
