#include "render/image_block.h"

#include <algorithm>
#include <cmath>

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
      border_(int(std::ceil(filter.radius() - 0.5f))), filter_(&filter) {
  data_.assign(4 * size_t(stored_width()) * stored_height(), 0.0f);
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
    float* row = &data_[4 * (size_t(y) * stored_width() + xmin)];
    for (int i = 0; i < nx; ++i) {
      const float w = wx[i] * wy;
      row[4 * i + 0] += w * radiance.x;
      row[4 * i + 1] += w * radiance.y;
      row[4 * i + 2] += w * radiance.z;
      row[4 * i + 3] += w;
    }
  }
}

}  // namespace lanes
