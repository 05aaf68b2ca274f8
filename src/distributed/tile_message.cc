#include "distributed/tile_message.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <utility>

#include "core/error.h"

namespace lanes {
namespace {

struct TileHeader {
  int32_t index;
  uint32_t complete;
  uint64_t rays;
  uint64_t floats;  ///< sums that follow, all blocks together
};

}  // namespace

std::vector<std::byte> PackTile(int index, const RenderedTile& tile) {
  const std::vector<ImageBlock*> blocks = tile.Blocks();
  TileHeader header{int32_t(index), tile.complete ? 1u : 0u, tile.rays, 0};
  for (const ImageBlock* b : blocks) header.floats += b->sums().size();
  std::vector<std::byte> bytes(sizeof header + header.floats * sizeof(float));
  std::memcpy(bytes.data(), &header, sizeof header);
  std::byte* at = bytes.data() + sizeof header;
  for (const ImageBlock* b : blocks) {
    const std::span<const float> sums = std::as_const(*b).sums();
    std::memcpy(at, sums.data(), sums.size_bytes());
    at += sums.size_bytes();
  }
  return bytes;
}

RenderedTile UnpackTile(std::span<const std::byte> bytes, FrameRender& frame, int* index) {
  TileHeader header;
  if (bytes.size() < sizeof header) throw Error("a rank sent a tile message too short for its header");
  std::memcpy(&header, bytes.data(), sizeof header);
  if (header.index < 0 || header.index >= frame.tile_count())
    throw Error("a rank sent tile " + std::to_string(header.index) + " of a render with " +
                std::to_string(frame.tile_count()) + " tiles");
  RenderedTile tile = frame.EmptyTile(header.index);
  const std::vector<ImageBlock*> blocks = tile.Blocks();
  uint64_t floats = 0;
  for (const ImageBlock* b : blocks) floats += b->sums().size();
  if (floats != header.floats || bytes.size() != sizeof header + floats * sizeof(float))
    throw Error("a rank sent tile " + std::to_string(header.index) + " with " + std::to_string(header.floats) +
                " sums where this frame's tile has " + std::to_string(floats) + " (different options on that rank?)");
  const std::byte* at = bytes.data() + sizeof header;
  for (ImageBlock* b : blocks) {
    const std::span<float> sums = b->sums();
    std::memcpy(sums.data(), at, sums.size_bytes());
    at += sums.size_bytes();
  }
  tile.complete = header.complete != 0;
  tile.rays = header.rays;
  *index = header.index;
  return tile;
}

}  // namespace lanes
