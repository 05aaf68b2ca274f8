#pragma once
// This process's place in an MPI job: MPI initialised for the object's lifetime, a private
// communicator (lanes' messages never meet a library's), and the collectives lanes needs.
// Only the thread that made the object calls MPI (MPI_THREAD_FUNNELED): render threads hand
// their work to it (distributed/tile_mailbox.h).

#include <mpi.h>

#include <cstddef>
#include <span>
#include <vector>

#include "core/rank_group.h"

namespace lanes {

class MpiWorld final : public RankGroup {
 public:
  /// MPI_Init_thread; throws Error when MPI cannot give the funneled thread level.
  MpiWorld();
  /// MPI_Finalize (every rank reaches it; it waits for the others).
  ~MpiWorld() override;
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<std::vector<std::byte>> AllGather(std::span<const std::byte> mine) const override;

  MPI_Comm comm() const { return comm_; }
  /// Ends every rank of the job now with exit status `code`: for a failure with no orderly
  /// way out (ranks waiting in a collective, or a rank that stopped answering).
  [[noreturn]] void Abort(int code) const;

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
};

}  // namespace lanes
