#include "distributed/mpi_world.h"

#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "distributed/mpi_environment.h"

namespace lanes {

MpiWorld::MpiWorld() {
  PreferSharedMemoryOnOneNode();
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw Error("MPI does not offer MPI_THREAD_FUNNELED, which the renderer's threads need");
  }
  MPI_Comm_dup(MPI_COMM_WORLD, &comm_);
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
}

MpiWorld::~MpiWorld() {
  if (comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
  MPI_Finalize();
}

std::vector<std::vector<std::byte>> MpiWorld::AllGather(std::span<const std::byte> mine) const {
  // Sizes first, then the bytes; MPI counts are int, so a rank's share must stay under 2 GiB.
  if (mine.size() > size_t(INT32_MAX)) throw Error("a rank's share of a gather exceeds 2 GiB");
  const int count = int(mine.size());
  std::vector<int> counts(size_), offsets(size_);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_);
  int64_t total = 0;
  for (int r = 0; r < size_; ++r) {
    offsets[r] = int(total);
    total += counts[r];
  }
  if (total > INT32_MAX) throw Error("a gather across ranks exceeds 2 GiB");
  std::vector<std::byte> all(static_cast<size_t>(total));
  MPI_Allgatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE, comm_);
  std::vector<std::vector<std::byte>> by_rank(size_);
  for (int r = 0; r < size_; ++r)
    by_rank[r].assign(all.begin() + offsets[r], all.begin() + offsets[r] + counts[r]);
  return by_rank;
}

void MpiWorld::Abort(int code) const {
  MPI_Abort(comm_, code);
  std::_Exit(code);  // MPI_Abort does not return; this is for the compiler
}

}  // namespace lanes
