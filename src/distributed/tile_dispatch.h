#pragma once
// How the ranks of a distributed render share out the frame's tiles (`lanes render
// --tile-dispatch`). Plain C++, no MPI: the command line names it in builds without MPI too.

namespace lanes {

enum class TileDispatch {
  /// Rank 0 answers each rank's request for a tile with a message (tile_requests.h).
  kRankZero,
  /// Each rank takes the next tile from a counter in rank 0's memory with MPI one-sided
  /// atomics, rank 0 never in the loop (tile_counter.h).
  kCounter,
};

/// The option's spelling: "rank0" or "counter".
constexpr const char* TileDispatchName(TileDispatch d) { return d == TileDispatch::kCounter ? "counter" : "rank0"; }

}  // namespace lanes
