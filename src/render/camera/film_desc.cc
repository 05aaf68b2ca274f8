#include "render/camera/film_desc.h"

#include <string>

#include "core/error.h"

namespace lanes {

PixelWindow FilmDesc::CropWindow(int frame_width, int frame_height) const {
  const int w = crop_width == 0 ? frame_width : crop_width, h = crop_height == 0 ? frame_height : crop_height;
  const PixelWindow crop{crop_offset_x, crop_offset_y, crop_offset_x + w, crop_offset_y + h};
  if (crop_offset_x < 0 || crop_offset_y < 0 || w <= 0 || h <= 0 || crop.x1 > frame_width || crop.y1 > frame_height)
    throw Error("film: the crop window of " + std::to_string(w) + "x" + std::to_string(h) + " pixels at (" +
                std::to_string(crop_offset_x) + ", " + std::to_string(crop_offset_y) + ") does not lie in the " +
                std::to_string(frame_width) + "x" + std::to_string(frame_height) + " frame");
  return crop;
}

}  // namespace lanes
