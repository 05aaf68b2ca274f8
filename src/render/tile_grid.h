#pragma once
// The frame's fixed grid of square tiles, and the pixel windows (crops) a render may cover.
// The grid is anchored at the frame's corner whatever the window, so a tile's samples, and the
// order its block joins the film, never depend on which part of the frame is rendered.

#include <vector>

#include "render/camera/pixel_window.h"

namespace lanes {

struct TileRect {
  int x0 = 0, y0 = 0, width = 0, height = 0;
};

inline constexpr int kTileSize = 32;

class TileGrid {
 public:
  TileGrid(int frame_width, int frame_height);

  int tiles_x() const { return tiles_x_; }
  int tiles_y() const { return tiles_y_; }
  int count() const { return tiles_x_ * tiles_y_; }
  /// Tile t of the frame, row by row from the top left.
  TileRect Tile(int t) const;
  /// The frame's tiles, in grid order, whose pixels grown by `border` on every side (a block's
  /// filter footprint) reach `window`: exactly the tiles whose samples land in it.
  std::vector<int> TilesReaching(const PixelWindow& window, int border) const;

 private:
  int width_, height_, tiles_x_, tiles_y_;
};

}  // namespace lanes
