#include "distributed/tile_source.h"

#include "distributed/tile_counter.h"
#include "distributed/tile_requests.h"

namespace lanes {

std::unique_ptr<TileSource> MakeTileSource(TileDispatch dispatch, const MpiWorld& world, int tile_count) {
  if (dispatch == TileDispatch::kCounter) return std::make_unique<TileCounter>(world, tile_count);
  return std::make_unique<TileRequests>(world, tile_count);
}

}  // namespace lanes
