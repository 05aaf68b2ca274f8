#pragma once
// A PNG's samples as the file stores them, for textures that decide themselves how to decode
// them (Mitsuba 3's bitmap: sRGB or raw, grey kept grey, alpha dropped rather than composited).

#include <cstdint>
#include <string>
#include <vector>

namespace lanes {

/// Interleaved samples, row-major, top row first.
struct PngSamples {
  int width = 0, height = 0;
  int channels = 0;   ///< 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
  int bit_depth = 8;  ///< 8 or 16: samples run 0 .. 255 or 0 .. 65535
  std::vector<uint16_t> samples;
};

/// Reads a PNG as Mitsuba 3's bitmap reader does: palette images become RGB, grey of 1, 2 or
/// 4 bits becomes 8-bit, a tRNS chunk becomes an alpha channel; no gamma, background or
/// alpha processing. Records the file for the scene's input hash. Throws Error naming the file
/// when it cannot be opened or decoded.
PngSamples ReadPngSamples(const std::string& path);

}  // namespace lanes
