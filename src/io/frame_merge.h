#pragma once
// Assembling a frame from parts rendered apart (`lanes render --crop` on a render farm): the
// checks that the parts belong to one render and cover its frame exactly once, and the copy.

#include <span>
#include <string>

#include "io/image_io.h"

namespace lanes {

/// One part of a frame: a lanes EXR as read, and the file it came from (for messages).
struct FramePart {
  std::string path;
  ExrImage exr;
};

/// "[x0,x1) x [y0,y1)": a window as the merge's messages print it.
std::string DescribeWindow(const PixelWindow& w);

/// Throws Error naming the file(s) and the field or pixels unless the parts are complete
/// renders with lanes' stamp, of one frame size, scene hash, spp and seed, with the same
/// channels, whose data windows lie in the frame and cover it with neither an overlap nor a gap.
void CheckFrameParts(std::span<const FramePart> parts);

/// CheckFrameParts, then the whole frame: every channel of every part copied to its place,
/// the parts' header with the data window the whole display window.
ExrImage MergeFrameParts(std::span<const FramePart> parts);

}  // namespace lanes
