#include "distributed/tile_requests.h"

#include "distributed/message_tags.h"

namespace lanes {
namespace {

// A grant that is not a tile index.
constexpr int32_t kNoMoreTiles = -1;
constexpr int32_t kAbortRender = -2;

}  // namespace

TileRequests::TileRequests(const MpiWorld& world, int tile_count) : world_(world), tile_count_(tile_count) {}

bool TileRequests::Refill(TileMailbox& mailbox, int hold) {
  return world_.rank() == 0 ? RefillRoot(mailbox, hold) : RefillWorker(mailbox, hold);
}

bool TileRequests::RefillRoot(TileMailbox& mailbox, int hold) {
  ReapGrants();
  bool busy = false;
  for (; !stopped_ && next_ < tile_count_ && mailbox.held() < hold; busy = true) mailbox.Give(next_++);
  return busy;
}

bool TileRequests::RefillWorker(TileMailbox& mailbox, int hold) {
  bool busy = false;
  for (; !stopped_ && mailbox.held() + asked_ < hold; ++asked_, busy = true)
    MPI_Send(nullptr, 0, MPI_BYTE, 0, kRequestTag, world_.comm());
  for (int flag = 1; asked_ > 0;) {
    MPI_Iprobe(0, kGrantTag, world_.comm(), &flag, MPI_STATUS_IGNORE);
    if (!flag) break;
    int32_t grant = 0;
    MPI_Recv(&grant, 1, MPI_INT32_T, 0, kGrantTag, world_.comm(), MPI_STATUS_IGNORE);
    --asked_, busy = true;
    // A tile granted after this rank stopped asking is dropped: rank 0 no longer counts on it.
    if (grant >= 0 && !stopped_) mailbox.Give(grant);
    else if (grant < 0) stopped_ = true;
    if (grant == kAbortRender) aborted_ = true;
  }
  return busy;
}

void TileRequests::Answer(int from) {
  int32_t grant = answer_abort_ ? kAbortRender : kNoMoreTiles;
  if (!stopped_ && next_ < tile_count_) grant = next_++;
  grants_.push_back({grant, MPI_REQUEST_NULL});
  MPI_Isend(&grants_.back().grant, 1, MPI_INT32_T, from, kGrantTag, world_.comm(), &grants_.back().request);
}

void TileRequests::Stop(bool abort) {
  stopped_ = true;
  if (world_.rank() == 0 && abort) answer_abort_ = true;
}

bool TileRequests::Ended() const {
  if (world_.rank() == 0) return stopped_ || next_ == tile_count_;
  return stopped_ && asked_ == 0;
}

void TileRequests::ReapGrants() {
  while (!grants_.empty()) {
    int done = 0;
    MPI_Test(&grants_.front().request, &done, MPI_STATUS_IGNORE);
    if (!done) break;
    grants_.pop_front();
  }
}

}  // namespace lanes
