#pragma once
// The hand-off between a rank's MPI thread and its render threads: tiles granted to the rank
// wait here for a thread, rendered tiles wait here (as bytes) for the MPI thread to send, and
// a render thread's failure waits here to be reported.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

namespace lanes {

class TileMailbox {
 public:
  /// MPI thread: tile `index` (of the frame render) is this rank's to render.
  void Give(int index);
  /// MPI thread: no more tiles will be given; waiting threads return -1.
  void Close();
  /// Render thread: the next tile to render, waiting for one; -1 once closed and empty.
  /// The tile counts as held until Done().
  int Take();
  /// Render thread: the tile taken last is finished; `bytes` (if not empty) go to rank 0.
  void Done(std::vector<std::byte> bytes);
  /// Render thread: rendering failed with `message` (the first failure is kept).
  void Fail(const std::string& message);

  /// MPI thread: rendered tiles waiting to be sent, taken out of the box.
  std::vector<std::vector<std::byte>> TakeOutgoing();
  /// Tiles given and not yet done (waiting or being rendered).
  int held() const;
  /// Nothing waiting, nothing being rendered, nothing to send.
  bool idle() const;
  /// The first failure, or empty.
  std::string failure() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable given_;
  std::deque<int> waiting_;
  int rendering_ = 0;
  bool closed_ = false;
  std::vector<std::vector<std::byte>> outgoing_;
  std::string failure_;
};

}  // namespace lanes
