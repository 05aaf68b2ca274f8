#pragma once
// Small helpers for parsing command-line values strictly.

#include <cstdint>
#include <string>

#include "core/pixel_window.h"

namespace lanes {

/// A command-line mistake: printed with the usage hint, exit status 2.
struct UsageError {
  std::string message;
};

/// Parses a whole decimal integer in [lo, hi] for option `option`, or throws UsageError.
int64_t ParseIntegerOption(const std::string& option, const std::string& text, int64_t lo, int64_t hi);
/// Parses an unsigned 64-bit integer, or throws UsageError.
uint64_t ParseSeedOption(const std::string& option, const std::string& text);
/// Parses "X0,Y0,X1,Y1" (four whole numbers, X0 < X1, Y0 < Y1, none negative) as the pixels
/// [X0, X1) x [Y0, Y1), or throws UsageError. Whether it fits the frame is CheckCropInFrame's.
PixelWindow ParseCropOption(const std::string& option, const std::string& text);
/// Throws UsageError unless the crop lies in a frame of width x height pixels.
void CheckCropInFrame(const std::string& option, const PixelWindow& crop, int width, int height);

}  // namespace lanes
