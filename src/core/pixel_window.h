#pragma once
// A rectangle of a frame's pixels: the whole frame, or the crop a render farm hands one job.
// In core because both the renderer (which pixels to render) and the image files (where a
// part sits in the frame) speak of it.

namespace lanes {

/// Pixels [x0, x1) x [y0, y1) of the frame.
struct PixelWindow {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  bool operator==(const PixelWindow&) const = default;
};

}  // namespace lanes
