#pragma once
// Open MPI settings lanes chooses for itself before MPI_Init, where the user has not.

#include <cstdlib>
#include <string>

namespace lanes {

/// On a job whose ranks all share one node, asks Open MPI for its own point-to-point layer
/// (ob1, over shared memory) instead of letting it probe for UCX first: on one node every
/// message goes through shared memory either way, and the probe is most of the job's start-up
/// (docs/performance.md, "Distributed rendering"). Across nodes, and whenever the user set
/// OMPI_MCA_pml, Open MPI chooses as it always does (UCX is the fast path on InfiniBand).
inline void PreferSharedMemoryOnOneNode() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  if (!size || !local || std::string(size) != local || std::getenv("OMPI_MCA_pml")) return;
  ::setenv("OMPI_MCA_pml", "ob1", /*overwrite=*/0);
}

}  // namespace lanes
