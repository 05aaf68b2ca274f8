#include "render/image_block.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "simd/splat.h"

namespace lanes {
namespace {

// floor/ceil without libm calls: the baseline x86-64 target has no SSE4.1 round instruction,
// so std::floor would be a function call, four of them per splatted sample.
inline int FloorToInt(float x) {
  const int i = int(x);
  return float(i) > x ? i - 1 : i;
}
inline int CeilToInt(float x) {
  const int i = int(x);
  return float(i) < x ? i + 1 : i;
}

}  // namespace

ImageBlock::ImageBlock(int x0, int y0, int width, int height, const ReconstructionFilter& filter)
    : x0_(x0), y0_(y0), width_(width), height_(height),
      border_(int(std::ceil(filter.radius() - 0.5f))), pitch_((stored_width() + 3) / 4 * 4),
      filter_(&filter) {
  constexpr size_t kAlignBytes = 64;
  storage_.assign(4 * size_t(pitch_) * stored_height() + kAlignBytes / sizeof(float), 0.0f);
  const size_t misalignment = reinterpret_cast<uintptr_t>(storage_.data()) % kAlignBytes;
  data_ = storage_.data() + (kAlignBytes - misalignment) % kAlignBytes / sizeof(float);
}

void ImageBlock::Put(Vec2 pos, Vec3 radiance) {
  // Pixel centres are at i + 0.5; move to stored coordinates where centre i sits at i.
  const float px = pos.x - 0.5f - float(x0()), py = pos.y - 0.5f - float(y0());
  const float r = filter_->radius();
  const int xmin = std::max(0, CeilToInt(px - r));
  const int xmax = std::min(stored_width() - 1, FloorToInt(px + r));
  const int ymin = std::max(0, CeilToInt(py - r));
  const int ymax = std::min(stored_height() - 1, FloorToInt(py + r));
  float wx[16];
  const int nx = std::min(16, xmax - xmin + 1);
  for (int i = 0; i < nx; ++i) wx[i] = filter_->EvalTabulated(float(xmin + i) - px);
  for (int y = ymin; y <= ymax; ++y) {
    const float wy = filter_->EvalTabulated(float(y) - py);
    float* row = &data_[4 * (size_t(y) * pitch_ + xmin)];
    for (int i = 0; i < nx; ++i) {
      const float w = wx[i] * wy;
      row[4 * i + 0] += w * radiance.x;
      row[4 * i + 1] += w * radiance.y;
      row[4 * i + 2] += w * radiance.z;
      row[4 * i + 3] += w;
    }
  }
}

void ImageBlock::PutBatch(std::span<const Vec2> positions, std::span<const Vec3> radiance) {
  SplatTarget target;
  target.data = data_;
  target.width = stored_width();
  target.height = stored_height();
  target.pitch = pitch_;
  target.origin_x = float(x0());
  target.origin_y = float(y0());
  target.radius = filter_->radius();
  target.table = filter_->table();
  target.table_size = ReconstructionFilter::kTableSize;
  target.table_scale = filter_->table_scale();
  SplatSamples(target, positions, radiance);
}

}  // namespace lanes
