#include "render/tile_grid.h"

#include <algorithm>

namespace lanes {

TileGrid::TileGrid(int frame_width, int frame_height)
    : width_(frame_width),
      height_(frame_height),
      tiles_x_((frame_width + kTileSize - 1) / kTileSize),
      tiles_y_((frame_height + kTileSize - 1) / kTileSize) {}

TileRect TileGrid::Tile(int t) const {
  TileRect r;
  r.x0 = (t % tiles_x_) * kTileSize;
  r.y0 = (t / tiles_x_) * kTileSize;
  r.width = std::min(kTileSize, width_ - r.x0);
  r.height = std::min(kTileSize, height_ - r.y0);
  return r;
}

std::vector<int> TileGrid::TilesReaching(const PixelWindow& window, int border) const {
  std::vector<int> tiles;
  for (int t = 0; t < count(); ++t) {
    const TileRect r = Tile(t);
    const bool reaches = r.x0 - border < window.x1 && r.x0 + r.width + border > window.x0 &&
                         r.y0 - border < window.y1 && r.y0 + r.height + border > window.y0;
    if (reaches) tiles.push_back(t);
  }
  return tiles;
}

}  // namespace lanes
