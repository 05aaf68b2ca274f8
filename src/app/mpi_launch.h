#pragma once
// Whether this process was started by an MPI launcher (mpirun, mpiexec, srun with PMIx): its
// environment names a rank. Read before MPI is touched, so a plain run never initialises MPI,
// and a build without MPI can refuse to render the same frame once per rank.

#include <cstdlib>

namespace lanes {

inline bool LaunchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK", "MPI_LOCALRANKID"})
    if (std::getenv(name)) return true;
  return false;
}

}  // namespace lanes
