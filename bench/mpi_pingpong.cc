// The point-to-point costs the distributed render's model needs (docs/distributed.md): the
// latency of an empty message and the time of a message the size of a tile, measured by
// ping-pong between ranks 0 and 1 of `mpirun -np 2 lanes_mpi_pingpong [BYTES...]`. Prints one
// JSON line: {"latency_us": .., "sizes": [{"bytes": B, "one_way_us": .., "mb_per_s": ..}, ...]}.
// With --startup-only it starts MPI and ends at once: timed from outside, the job start-up.
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

/// Median one-way time, in microseconds, of a `bytes`-byte message between ranks 0 and 1.
double OneWayMicroseconds(int rank, size_t bytes) {
  std::vector<char> buffer(std::max<size_t>(bytes, 1));
  const int kRounds = 15, kTrips = 200;
  std::vector<double> per_trip;
  for (int round = 0; round < kRounds; ++round) {
    MPI_Barrier(MPI_COMM_WORLD);
    const double start = MPI_Wtime();
    for (int trip = 0; trip < kTrips; ++trip) {
      if (rank == 0) {
        MPI_Send(buffer.data(), int(bytes), MPI_BYTE, 1, 0, MPI_COMM_WORLD);
        MPI_Recv(buffer.data(), int(bytes), MPI_BYTE, 1, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      } else if (rank == 1) {
        MPI_Recv(buffer.data(), int(bytes), MPI_BYTE, 0, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        MPI_Send(buffer.data(), int(bytes), MPI_BYTE, 0, 0, MPI_COMM_WORLD);
      }
    }
    per_trip.push_back((MPI_Wtime() - start) / kTrips / 2 * 1e6);
  }
  std::sort(per_trip.begin(), per_trip.end());
  return per_trip[per_trip.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  if (argc > 1 && std::string(argv[1]) == "--startup-only") {
    MPI_Finalize();
    return 0;
  }
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size < 2) {
    if (rank == 0) std::fprintf(stderr, "lanes_mpi_pingpong: run it under mpirun -np 2\n");
    MPI_Finalize();
    return 2;
  }
  std::vector<size_t> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(size_t(std::strtoull(argv[i], nullptr, 10)));
  if (sizes.empty()) sizes = {20760, 1 << 20};
  const double latency = OneWayMicroseconds(rank, 0);
  std::string json = "{\"latency_us\": " + std::to_string(latency) + ", \"sizes\": [";
  for (size_t i = 0; i < sizes.size(); ++i) {
    const double us = OneWayMicroseconds(rank, sizes[i]);
    json += (i ? ", " : "") + std::string("{\"bytes\": ") + std::to_string(sizes[i]) +
            ", \"one_way_us\": " + std::to_string(us) + ", \"mb_per_s\": " + std::to_string(double(sizes[i]) / us) + "}";
  }
  json += "]}";
  if (rank == 0) std::printf("%s\n", json.c_str());
  MPI_Finalize();
  return 0;
}
