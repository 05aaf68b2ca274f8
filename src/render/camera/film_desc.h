#pragma once
// What a scene file says about its film, in Mitsuba 3's terms (hdrfilm): the frame's size, a
// crop window and whether the image carries alpha.

#include "core/pixel_window.h"

namespace lanes {

enum class PixelFormat {
  kRgb,
  /// R, G, B and A, A the coverage: the filtered fraction of a pixel's camera rays that hit
  /// geometry (or all of them where an environment emitter is there to be seen), as
  /// Mitsuba's hdrfilm rgba with its path integrator.
  kRgba,
};

/// Mitsuba's hdrfilm parameters (the reconstruction filter is Scene::filter). The render
/// takes the frame's size from the camera: width and height are for making its CameraDesc.
struct FilmDesc {
  int width = 768, height = 576;
  /// The crop window: the image is crop_width x crop_height, its pixels exactly those of the
  /// whole frame's render at [offset, offset + size). A size of 0 means the frame's own
  /// (Mitsuba's default: no crop).
  int crop_offset_x = 0, crop_offset_y = 0;
  int crop_width = 0, crop_height = 0;
  PixelFormat pixel_format = PixelFormat::kRgb;

  /// The crop in a frame of frame_width x frame_height pixels (the whole frame when there is
  /// none). Throws Error when it is empty or does not lie in the frame.
  PixelWindow CropWindow(int frame_width, int frame_height) const;
};

}  // namespace lanes
