#pragma once
// The tags of lanes' messages on the world's private communicator, in one place so that the
// tile sources (tile_source.h) and the render loop never reuse one another's.

namespace lanes {

enum MessageTag : int {
  kRequestTag = 1,      ///< rank -> 0: one more tile, please (no payload; tile_requests.h)
  kGrantTag = 2,        ///< 0 -> rank: int32 tile index, or its end (tile_requests.h)
  kTileTag = 3,         ///< rank -> 0: a rendered tile (tile_message.h)
  kInterruptedTag = 4,  ///< rank -> 0: it caught a signal; the job stops and writes what it has
  kFailureTag = 5,      ///< rank -> 0: rendering failed there; the text of the error
  kDoneTag = 6,         ///< rank -> 0: its RankFigures; it sends nothing more
};

}  // namespace lanes
