#pragma once
// How a rank gets its next tiles, as its MPI thread sees it: rank 0 as the dispatcher
// (tile_requests.h) or a shared counter in an MPI window (tile_counter.h). The render loop
// (distributed_render.cc) is the same for both; only who decides which rank renders which
// tile changes, never the image (tiles merge in grid order whoever rendered them).

#include <memory>

#include "distributed/mpi_world.h"
#include "distributed/tile_dispatch.h"
#include "distributed/tile_mailbox.h"

namespace lanes {

class TileSource {
 public:
  virtual ~TileSource() = default;

  /// MPI thread: takes tiles (or asks for them) until `mailbox` holds `hold`, counting those
  /// asked for and not yet come, and gives the mailbox those that came. True when anything
  /// happened (the caller's idle nap starts over).
  virtual bool Refill(TileMailbox& mailbox, int hold) = 0;
  /// Rank 0: answers rank `from`'s request for a tile (a kRequestTag message), when the
  /// source works by messages; a source that does not never gets one.
  virtual void Answer(int from) = 0;
  /// On rank 0: no rank gets a tile any more (`abort`: the others are to stop as after a
  /// failure). On the others: this rank asks for no more; tiles that still come are dropped.
  virtual void Stop(bool abort) = 0;
  /// No tile will come to this rank any more, and none it asked for is on its way; on rank 0,
  /// every tile of the frame has been handed out (or the handing out was stopped).
  virtual bool Ended() const = 0;
  /// This rank learnt that the render failed elsewhere.
  virtual bool Aborted() const = 0;
  /// Called once at the end of the render, by every rank (after its kDoneTag on the others).
  /// `everyone_reported`: rank 0 heard from every rank, so a collective cannot hang on a dead
  /// one; when false the job is about to end with MpiWorld::Abort.
  virtual void Finish(bool everyone_reported) = 0;
};

/// A collective (all ranks call it with the same arguments): the source for `dispatch` over
/// the frame's `tile_count` tiles.
std::unique_ptr<TileSource> MakeTileSource(TileDispatch dispatch, const MpiWorld& world, int tile_count);

}  // namespace lanes
