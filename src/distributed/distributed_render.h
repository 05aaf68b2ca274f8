#pragma once
// One frame rendered by every rank of an MPI job. Tiles are handed out one at a time as ranks
// ask (by rank 0 or from a shared counter, tile_source.h; so a slow or busy node renders fewer
// of them); rank 0 renders its own share, and merges
// every tile into its film in grid order: the image is bit for bit the single-process one,
// whatever the number of ranks and threads. See docs/distributed.md for the protocol, its
// costs and how it ends on an interrupt or a failure.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "distributed/mpi_world.h"
#include "distributed/tile_dispatch.h"
#include "render/renderer.h"

namespace lanes {

/// What one rank did, for the statistics rank 0 reports.
struct RankFigures {
  int32_t rank = 0;
  int32_t threads = 0;
  int32_t tiles = 0;        ///< tiles it rendered
  int32_t interrupted = 0;  ///< 1 when it stopped on a signal of its own
  uint64_t rays = 0;
  double busy_ms = 0;       ///< time its threads spent rendering tiles, averaged over its threads
  double finish_ms = 0;     ///< when its last tile was done, from the start of the render
};

struct DistributedRender {
  enum class End { kComplete, kInterrupted, kFailed };
  End end = End::kComplete;
  /// On rank 0: the frame (after an interrupt, the tiles that came; after a failure, nothing
  /// to write). On the other ranks: only the counts.
  RenderResult result;
  /// On rank 0: every rank's figures, by rank (ranks that never reported are missing).
  std::vector<RankFigures> ranks;
  /// On rank 0: why the render did not complete (the failing rank's error, the ranks that did
  /// not report back). Empty when it completed.
  std::string message;
  /// On rank 0: whether every rank reported back. When one did not, the caller must end the
  /// job with MpiWorld::Abort after writing what it has, or the silent rank may wait for ever.
  bool all_reported = true;
  /// On rank 0: the tiles that came from other ranks, their bytes, and the time rank 0's MPI
  /// thread spent receiving them (the per-tile cost docs/distributed.md models).
  int gathered_tiles = 0;
  uint64_t gathered_bytes = 0;
  double gather_ms = 0;
};

/// Renders on every rank (a collective: all ranks call it with the same scene and options).
/// `options.cancel` is this rank's interrupt flag; options.progress is called on rank 0 with
/// the fraction of the frame's tiles merged. `threads` is this rank's render thread count;
/// `dispatch` how the tiles are handed out (the same on every rank).
DistributedRender RenderOnRanks(const Scene& scene, const RenderOptions& options, const MpiWorld& world,
                                int threads, TileDispatch dispatch = TileDispatch::kRankZero);

}  // namespace lanes
