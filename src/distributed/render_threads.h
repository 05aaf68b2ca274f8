#pragma once
// A rank's render threads in a distributed render: they take tiles from the mailbox until it
// closes, and either merge them into this rank's film (rank 0) or pack them for the MPI thread
// to send (tile_message.h). Their per-thread figures add up to the rank's RankFigures.

#include <cstdint>
#include <thread>
#include <vector>

#include "core/timer.h"
#include "distributed/distributed_render.h"
#include "distributed/tile_mailbox.h"
#include "render/frame_render.h"

namespace lanes {

class RenderThreads {
 public:
  /// Starts `count` threads on `frame`'s tiles from `mailbox`; `merge_here` on rank 0. Times
  /// are read from `clock`, which outlives the threads.
  RenderThreads(FrameRender& frame, TileMailbox& mailbox, int count, bool merge_here, const Timer& clock);
  /// Joins (the mailbox must be closed first, or this waits for ever).
  ~RenderThreads() { Join(); }
  RenderThreads(const RenderThreads&) = delete;
  RenderThreads& operator=(const RenderThreads&) = delete;

  /// Waits for the threads to end (after TileMailbox::Close).
  void Join();
  /// The rank's figures, once joined.
  RankFigures Sum(int rank) const;

 private:
  struct PerThread {
    int tiles = 0;
    uint64_t rays = 0;
    double busy_ms = 0, finish_ms = 0;
  };
  void Loop(FrameRender& frame, TileMailbox& mailbox, bool merge_here, const Timer& clock, PerThread& mine);

  std::vector<PerThread> figures_;
  std::vector<std::thread> threads_;
};

}  // namespace lanes
