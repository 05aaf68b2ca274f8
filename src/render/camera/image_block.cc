#include "render/camera/image_block.h"

#include <algorithm>
#include <cmath>

#include "render/camera/filter.h"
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
    : border_(BorderFor(filter)), filter_(&filter) {
  Reset(x0, y0, width, height);
}

int ImageBlock::BorderFor(const ReconstructionFilter& filter) { return int(std::ceil(filter.radius() - 0.5f)); }

void ImageBlock::Reset(int x0, int y0, int width, int height) {
  x0_ = x0, y0_ = y0, width_ = width, height_ = height;
  // +0 everywhere: the SIMD splat's bit-exactness needs a buffer free of -0 (simd/splat.h).
  data_.assign(4 * size_t(stored_width()) * stored_height() + kSplatPadFloats, 0.0f);
}

void ImageBlock::Put(Vec2 pos, Vec3 radiance) {
  // Pixel centres are at i + 0.5; move to stored coordinates where centre i sits at i.
  const float px = pos.x - 0.5f - float(x0()), py = pos.y - 0.5f - float(y0());
  // Far off (or NaN), a sample lands nowhere; the integer conversions below need |x| < 2^31.
  if (!(std::fabs(px) < 0x1p30f && std::fabs(py) < 0x1p30f)) return;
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

static_assert(kSplatTableCells == ReconstructionFilter::kTableCells, "the splat kernel reads the filter table");

void ImageBlock::PutBatch(std::span<const Vec2> positions, std::span<const Vec3> radiance) {
  // The kernel cuts footprints at 16 rows, which Put does not; the scene loader allows radii
  // up to 7, which never need more.
  if (filter_->radius() >= 8.0f) {
    for (size_t i = 0; i < std::min(positions.size(), radiance.size()); ++i) Put(positions[i], radiance[i]);
    return;
  }
  SplatTarget target;
  target.data = data_.data();
  target.width = stored_width();
  target.height = stored_height();
  target.pitch = stored_width();
  target.origin_x = float(x0());
  target.origin_y = float(y0());
  target.radius = filter_->radius();
  target.base = filter_->base();
  target.slope = filter_->slope();
  target.table_scale = filter_->table_scale();
  SplatSamples(target, positions, radiance);
}

}  // namespace lanes
