#include "render/camera/film.h"

#include <algorithm>

namespace lanes {

uint64_t RenderImageBytes(int width, int height) {
  const uint64_t pixels = uint64_t(std::max(width, 0)) * uint64_t(std::max(height, 0));
  // Blocks store 4 floats per pixel over the tile plus a border of up to 7 pixels (the
  // loader's largest filter radius, 7): (32 + 14)^2 / 32^2 of the tile's own pixels.
  constexpr uint64_t kBlockBytesPer1024Pixels = 16 * 46 * 46;
  const uint64_t film = 16 * pixels, blocks = pixels * kBlockBytesPer1024Pixels / 1024;
  const uint64_t resolved = 12 * pixels, png = 3 * pixels;
  return film + blocks + resolved + png;
}

Film::Film(int width, int height, int block_count, const ReconstructionFilter& filter)
    : width_(width), height_(height), filter_(&filter), pending_(block_count) {}

std::unique_ptr<ImageBlock> Film::NewBlock(int x0, int y0, int width, int height) {
  std::unique_ptr<ImageBlock> block;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!free_.empty()) {
      block = std::move(free_.back());
      free_.pop_back();
    }
  }
  if (!block) return std::make_unique<ImageBlock>(x0, y0, width, height, *filter_);
  block->Reset(x0, y0, width, height);
  return block;
}

void Film::MergeInOrder(int index, std::unique_ptr<ImageBlock> block) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_[index] = std::move(block);
  while (next_ < int(pending_.size()) && pending_[next_]) {
    Accumulate(*pending_[next_]);
    free_.push_back(std::move(pending_[next_]));
    ++next_;
  }
}

void Film::MergeWhatCame() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (; next_ < int(pending_.size()); ++next_) {
    if (!pending_[next_]) continue;
    Accumulate(*pending_[next_]);
    free_.push_back(std::move(pending_[next_]));
  }
}

void Film::Recycle(std::unique_ptr<ImageBlock> block) {
  if (!block) return;
  std::lock_guard<std::mutex> lock(mutex_);
  free_.push_back(std::move(block));
}

void Film::Accumulate(const ImageBlock& block) {
  // A film that only hands out blocks (a render process whose tiles merge elsewhere) never
  // holds the frame's sums.
  if (sums_.empty()) sums_.assign(4 * size_t(width_) * height_, 0.0f);
  for (int y = 0; y < block.stored_height(); ++y) {
    const int iy = block.y0() + y;
    if (iy < 0 || iy >= height_) continue;
    for (int x = 0; x < block.stored_width(); ++x) {
      const int ix = block.x0() + x;
      if (ix < 0 || ix >= width_) continue;
      const float* src = block.Pixel(x, y);
      float* dst = &sums_[4 * (size_t(iy) * width_ + ix)];
      for (int c = 0; c < 4; ++c) dst[c] += src[c];
    }
  }
}

std::vector<float> Film::Resolve() const { return Resolve(PixelWindow{0, 0, width_, height_}); }

std::vector<float> Film::Resolve(const PixelWindow& window) const {
  // A plain vector for the callers; its storage still lies on huge pages through the global
  // operator new (core/huge_pages.h).
  std::vector<float> rgb(3 * size_t(window.width()) * window.height(), 0.0f);
  if (sums_.empty()) return rgb;
  for (int y = 0; y < window.height(); ++y)
    for (int x = 0; x < window.width(); ++x) {
      const float* s = &sums_[4 * (size_t(window.y0 + y) * width_ + window.x0 + x)];
      float* out = &rgb[3 * (size_t(y) * window.width() + x)];
      if (s[3] != 0)
        for (int c = 0; c < 3; ++c) out[c] = s[c] / s[3];
    }
  return rgb;
}

}  // namespace lanes
