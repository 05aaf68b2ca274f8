#include "distributed/tile_counter.h"

namespace lanes {
namespace {

// Every access to the counter is an MPI_SUM, stopping included: a window's default
// accumulate_ops info ("same_op_no_op", MPI-3.1 section 11.2.1) lets MPI assume that
// concurrent accumulates to one place use one operation, so a MPI_REPLACE racing the others'
// MPI_SUM would not be atomic. Values from the abort mark up mean "abort"; from the tile
// count up, "no more tiles". Each fetch adds one, so a 64-bit counter never reaches the mark
// by counting.
constexpr int64_t kAbortMark = int64_t(1) << 48;

}  // namespace

TileCounter::TileCounter(const MpiWorld& world, int tile_count) : world_(world), tile_count_(tile_count) {
  const bool root = world.rank() == 0;
  int64_t* counter = nullptr;
  MPI_Win_allocate(root ? MPI_Aint(sizeof(int64_t)) : 0, int(sizeof(int64_t)), MPI_INFO_NULL, world.comm(), &counter,
                   &window_);
  MPI_Win_lock_all(0, window_);
  // The counter starts at 0 before anyone fetches: rank 0 stores it, makes the store visible
  // in the window (MPI_Win_sync, MPI-3.1 section 11.7), and the barrier holds the others back.
  if (root) {
    *counter = 0;
    MPI_Win_sync(window_);
  }
  MPI_Barrier(world.comm());
}

int64_t TileCounter::FetchAndAdd(int64_t amount) {
  int64_t before = 0;
  MPI_Fetch_and_op(&amount, &before, MPI_INT64_T, 0, 0, MPI_SUM, window_);
  MPI_Win_flush(0, window_);
  return before;
}

bool TileCounter::Refill(TileMailbox& mailbox, int hold) {
  bool busy = false;
  while (!ended_ && mailbox.held() < hold) {
    const int64_t tile = FetchAndAdd(1);
    busy = true;
    if (tile >= kAbortMark) ended_ = true, aborted_ = true;
    else if (tile >= tile_count_) ended_ = true;
    else mailbox.Give(int(tile));
  }
  return busy;
}

void TileCounter::Stop(bool abort) {
  ended_ = true;
  if (world_.rank() != 0 || (stopped_ && !abort)) return;
  // Past the last tile for "no more", past the abort mark for "abort" (after an interrupt
  // already pushed it past the last tile, a failure still moves it on to the mark).
  FetchAndAdd(abort ? kAbortMark : int64_t(tile_count_));
  stopped_ = true;
}

void TileCounter::Finish(bool everyone_reported) {
  if (window_ == MPI_WIN_NULL || (world_.rank() == 0 && !everyone_reported)) return;
  MPI_Win_unlock_all(window_);
  MPI_Win_free(&window_);
}

}  // namespace lanes
