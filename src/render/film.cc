#include "render/film.h"

#include <algorithm>

namespace lanes {

Film::Film(int width, int height, int block_count)
    : width_(width), height_(height), sums_(4 * size_t(width) * height, 0.0f),
      pending_(block_count) {}

void Film::MergeInOrder(int index, std::unique_ptr<ImageBlock> block) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_[index] = std::move(block);
  while (next_ < int(pending_.size()) && pending_[next_]) {
    Accumulate(*pending_[next_]);
    pending_[next_].reset();
    ++next_;
  }
}

void Film::Accumulate(const ImageBlock& block) {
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

std::vector<float> Film::Resolve() const {
  std::vector<float> rgb(3 * size_t(width_) * height_, 0.0f);
  for (size_t i = 0; i < size_t(width_) * height_; ++i) {
    const float w = sums_[4 * i + 3];
    if (w != 0)
      for (int c = 0; c < 3; ++c) rgb[3 * i + c] = sums_[4 * i + c] / w;
  }
  return rgb;
}

}  // namespace lanes
