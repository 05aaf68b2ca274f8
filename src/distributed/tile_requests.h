#pragma once
// Rank 0 as the tile dispatcher: every other rank sends a request per tile it wants and rank 0
// answers each with a grant, a tile index or the end of the handing out. Rank 0 takes its own
// tiles from the same count directly. Rank 0 never waits on a rank (its grants go with
// MPI_Isend), so a dead rank cannot hold it up.

#include <cstdint>
#include <deque>

#include "distributed/tile_source.h"

namespace lanes {

class TileRequests final : public TileSource {
 public:
  /// Not a collective: nothing is set up across ranks.
  TileRequests(const MpiWorld& world, int tile_count);

  bool Refill(TileMailbox& mailbox, int hold) override;
  void Answer(int from) override;
  void Stop(bool abort) override;
  bool Ended() const override;
  bool Aborted() const override { return aborted_; }
  void Finish(bool) override {}

 private:
  /// A grant rank 0 sent that MPI may still be sending: the int must outlive its send.
  struct PendingGrant {
    int32_t grant;
    MPI_Request request;
  };
  bool RefillRoot(TileMailbox& mailbox, int hold);
  bool RefillWorker(TileMailbox& mailbox, int hold);
  /// Rank 0: forgets the grant sends that completed.
  void ReapGrants();

  const MpiWorld& world_;
  const int tile_count_;
  int next_ = 0;        // rank 0: the next tile to hand out
  int asked_ = 0;       // the others: requests not answered yet
  bool stopped_ = false;
  bool aborted_ = false;   // the others: rank 0 answered that the render failed
  bool answer_abort_ = false;  // rank 0: the answers from now on say so
  std::deque<PendingGrant> grants_;  // a deque: pushing keeps the earlier elements in place
};

}  // namespace lanes
