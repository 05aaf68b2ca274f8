#pragma once
// A rendered tile as bytes, to travel from the rank that rendered it to rank 0's film. The
// blocks' sums go as they are, so the frame rank 0 assembles is bit for bit the one a single
// process would.

#include <cstddef>
#include <span>
#include <vector>

#include "render/frame_render.h"

namespace lanes {

/// Tile `index` of `frame`: its index, completeness, rays, then every block's sums in
/// RenderedTile::Blocks order.
std::vector<std::byte> PackTile(int index, const RenderedTile& tile);

/// The tile in `bytes`, in blocks from frame.EmptyTile. Throws Error when the bytes do not fit
/// the frame (a rank that loaded another scene or other options).
RenderedTile UnpackTile(std::span<const std::byte> bytes, FrameRender& frame, int* index);

}  // namespace lanes
