#pragma once
// Filtered sample accumulation for one tile, with a border for the filter's footprint.

#include <span>
#include <vector>

#include "core/vec.h"
#include "render/camera/filter.h"

namespace lanes {

/// Weighted RGB sums and weight sums for the pixels of a tile plus a border of
/// ceil(radius − 0.5) pixels, so samples near the tile's edge reach their neighbours.
class ImageBlock {
 public:
  /// (x0, y0) is the tile's first pixel in the image, (width, height) its size.
  ImageBlock(int x0, int y0, int width, int height, const ReconstructionFilter& filter);

  /// The border, in pixels, that a block keeps around its tile for this filter.
  static int BorderFor(const ReconstructionFilter& filter);

  /// Makes this block the empty block of another tile (same filter), reusing its storage:
  /// pages already touched are not faulted in again.
  void Reset(int x0, int y0, int width, int height);

  /// Splats radiance L of a sample at image position `pos` (pixel (i, j) covers [i, i+1]):
  /// every pixel whose centre is within the filter radius gets weight w(dx)·w(dy).
  /// The scalar reference for PutBatch.
  void Put(Vec2 pos, Vec3 radiance);
  /// Put(positions[i], radiance[i]) for every i in order, with bit-identical sums, but with
  /// each footprint row as whole SIMD vectors (one dispatch per call: pass whole batches).
  void PutBatch(std::span<const Vec2> positions, std::span<const Vec3> radiance);

  int x0() const { return x0_ - border_; }  ///< image x of the first stored column
  int y0() const { return y0_ - border_; }
  int stored_width() const { return width_ + 2 * border_; }
  int stored_height() const { return height_ + 2 * border_; }
  /// (r, g, b, weight) sums of stored pixel (x, y), stored coordinates.
  const float* Pixel(int x, int y) const { return &data_[4 * (size_t(y) * stored_width() + x)]; }
  /// Every stored pixel's (r, g, b, weight), row-major: what a block sent to another process
  /// carries, written back into an empty block of the same tile on arrival.
  std::span<const float> sums() const { return {data_.data(), 4 * size_t(stored_width()) * stored_height()}; }
  std::span<float> sums() { return {data_.data(), 4 * size_t(stored_width()) * stored_height()}; }

 private:
  int x0_, y0_, width_, height_, border_;
  const ReconstructionFilter* filter_;
  // The pixels, then kSplatPadFloats that PutBatch's vectors may reach.
  std::vector<float> data_;
};

}  // namespace lanes
