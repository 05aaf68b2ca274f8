#include "app/arguments.h"

#include <charconv>

namespace lanes {

int64_t ParseIntegerOption(const std::string& option, const std::string& text, int64_t lo, int64_t hi) {
  int64_t value = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty())
    throw UsageError{option + " expects a whole number, got '" + text + "'"};
  if (value < lo || value > hi)
    throw UsageError{option + " must be between " + std::to_string(lo) + " and " + std::to_string(hi) +
                     ", got " + text};
  return value;
}

uint64_t ParseSeedOption(const std::string& option, const std::string& text) {
  uint64_t value = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty())
    throw UsageError{option + " expects a non-negative whole number, got '" + text + "'"};
  return value;
}

PixelWindow ParseCropOption(const std::string& option, const std::string& text) {
  const std::string expected = option + " expects X0,Y0,X1,Y1 (four whole numbers, X1 and Y1 exclusive), got '" + text + "'";
  int values[4];
  const char* p = text.data();
  const char* const end = text.data() + text.size();
  for (int i = 0; i < 4; ++i) {
    if (i > 0) {
      if (p == end || *p != ',') throw UsageError{expected};
      ++p;
    }
    auto [ptr, ec] = std::from_chars(p, end, values[i]);
    if (ec != std::errc() || ptr == p) throw UsageError{expected};
    p = ptr;
  }
  if (p != end) throw UsageError{expected};
  const PixelWindow crop{values[0], values[1], values[2], values[3]};
  if (crop.x0 < 0 || crop.y0 < 0) throw UsageError{option + " " + text + ": X0 and Y0 must not be negative"};
  if (crop.x0 >= crop.x1 || crop.y0 >= crop.y1)
    throw UsageError{option + " " + text + ": needs X0 < X1 and Y0 < Y1 (X1 and Y1 are exclusive)"};
  return crop;
}

void CheckCropInFrame(const std::string& option, const PixelWindow& crop, int width, int height) {
  if (crop.x1 <= width && crop.y1 <= height) return;
  throw UsageError{option + " " + std::to_string(crop.x0) + "," + std::to_string(crop.y0) + "," +
                   std::to_string(crop.x1) + "," + std::to_string(crop.y1) + " does not lie in the frame of " +
                   std::to_string(width) + "x" + std::to_string(height) + " pixels (X1 <= " + std::to_string(width) +
                   ", Y1 <= " + std::to_string(height) + ")"};
}

}  // namespace lanes
