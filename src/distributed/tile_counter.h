#pragma once
// A shared tile counter in an MPI window on rank 0: every rank, rank 0's own MPI thread
// included, takes the next tile with an atomic fetch-and-add (MPI_Fetch_and_op, passive
// target). Where the transport does the atomic itself (Open MPI's osc/sm on one node, RDMA
// networks through osc/rdma or osc/ucx) no rank's tile waits for rank 0's MPI thread; over
// plain TCP Open MPI 4.1 falls back to osc/pt2pt, which is served when rank 0 next enters MPI,
// as a request is. Rank 0 ends the handing out early (an interrupt, a failure) by pushing the
// counter past the frame's last tile or past an abort mark; the others see it on their next
// fetch.

#include <cstdint>

#include "distributed/tile_source.h"

namespace lanes {

class TileCounter final : public TileSource {
 public:
  /// A collective: allocates the window (the counter on rank 0, at 0) and opens every rank's
  /// access epoch on it (MPI_Win_lock_all) for the whole render.
  TileCounter(const MpiWorld& world, int tile_count);
  /// Leaves the window to MPI_Abort unless Finish freed it: freeing is a collective, and a
  /// rank that never reported would never join it.
  ~TileCounter() override = default;

  bool Refill(TileMailbox& mailbox, int hold) override;
  void Answer(int) override {}
  void Stop(bool abort) override;
  bool Ended() const override { return ended_; }
  bool Aborted() const override { return aborted_; }
  /// Closes the epoch and frees the window (a collective) when everyone reported; on the other
  /// ranks always, since rank 0 either joins or ends the job.
  void Finish(bool everyone_reported) override;

 private:
  /// Adds `amount` to the counter; its value before.
  int64_t FetchAndAdd(int64_t amount);

  const MpiWorld& world_;
  const int tile_count_;
  MPI_Win window_ = MPI_WIN_NULL;
  bool ended_ = false, aborted_ = false, stopped_ = false;
};

}  // namespace lanes
