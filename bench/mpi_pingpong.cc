// The point-to-point costs the distributed render's model needs (docs/distributed.md): the
// latency of an empty message and the time of a message the size of a tile, measured by
// ping-pong between ranks 0 and 1 of `mpirun -np 2 lanes_mpi_pingpong [BYTES...]`, and the time
// rank 0 spends receiving one message of a stream that comes as tiles come, received as rank 0
// receives tiles. Prints one JSON line: {"latency_us": .., "sizes": [{"bytes": B,
// "one_way_us": .., "mb_per_s": .., "receive_us": ..}, ...]}.
// With --startup-only it starts MPI and ends at once: timed from outside, the job start-up.
// With --busy N each rank keeps N more threads reading memory meanwhile, as a rendering rank's
// render threads do: the MPI thread then shares its cores and caches with them, as in a render.
#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "distributed/mpi_environment.h"

namespace {

std::atomic<uint64_t> g_sink{0};  // what the busy threads read, kept so the reads stay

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

/// Median time, in microseconds, rank 0 spends receiving one `bytes`-byte message of a stream
/// from rank 1 that comes as tiles come (one every few hundred microseconds), received as rank 0
/// receives tiles: from the probe that finds it to the completed receive.
double ReceiveMicroseconds(int rank, size_t bytes) {
  std::vector<char> buffer(std::max<size_t>(bytes, 1)), incoming(std::max<size_t>(bytes, 1));
  const int kRounds = 9, kMessages = 100;
  std::vector<double> per_message;
  for (int round = 0; round < kRounds; ++round) {
    MPI_Barrier(MPI_COMM_WORLD);
    double receiving = 0;
    if (rank == 1) {
      for (int m = 0; m < kMessages; ++m) {
        MPI_Send(buffer.data(), int(bytes), MPI_BYTE, 0, 1, MPI_COMM_WORLD);
        std::this_thread::sleep_for(std::chrono::microseconds(300));
      }
    } else if (rank == 0) {
      for (int m = 0; m < kMessages;) {
        int flag = 0;
        MPI_Status status;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
        if (!flag) {
          std::this_thread::sleep_for(std::chrono::microseconds(25));
          continue;
        }
        const double start = MPI_Wtime();
        int count = 0;
        MPI_Get_count(&status, MPI_BYTE, &count);
        MPI_Request request;
        MPI_Irecv(incoming.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, &request);
        for (int done = 0; !done;) MPI_Test(&request, &done, MPI_STATUS_IGNORE);
        receiving += MPI_Wtime() - start;
        ++m;
      }
    }
    per_message.push_back(receiving / kMessages * 1e6);
  }
  std::sort(per_message.begin(), per_message.end());
  return per_message[per_message.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  lanes::PreferSharedMemoryOnOneNode();  // start MPI as lanes does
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
  int busy = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--busy" && i + 1 < argc) busy = std::atoi(argv[++i]);
    else sizes.push_back(size_t(std::strtoull(argv[i], nullptr, 10)));
  }
  std::atomic<bool> stop{false};
  std::vector<std::thread> spinners;
  for (int t = 0; t < busy; ++t)
    spinners.emplace_back([&stop] {
      // Scattered reads over 64 MiB, as a BVH walk makes them: they keep the caches as a
      // render keeps them (the MPI thread's data evicted between messages).
      std::vector<uint64_t> data(size_t(8) << 20, 1);
      uint64_t at = 0, sum = 0;
      while (!stop.load(std::memory_order_relaxed))
        for (int k = 0; k < 4096; ++k) {
          at = (at * 6364136223846793005ull + 1442695040888963407ull);
          sum += data[(at >> 20) & (data.size() - 1)];
        }
      g_sink.store(sum, std::memory_order_relaxed);
    });
  if (sizes.empty()) sizes = {20760, 1 << 20};
  const double latency = OneWayMicroseconds(rank, 0);
  std::string json = "{\"latency_us\": " + std::to_string(latency) + ", \"sizes\": [";
  for (size_t i = 0; i < sizes.size(); ++i) {
    const double us = OneWayMicroseconds(rank, sizes[i]);
    const double receive_us = ReceiveMicroseconds(rank, sizes[i]);
    json += (i ? ", " : "") + std::string("{\"bytes\": ") + std::to_string(sizes[i]) +
            ", \"one_way_us\": " + std::to_string(us) + ", \"mb_per_s\": " + std::to_string(double(sizes[i]) / us) +
            ", \"receive_us\": " + std::to_string(receive_us) + "}";
  }
  json += "]}";
  stop = true;
  for (std::thread& t : spinners) t.join();
  if (rank == 0) std::printf("%s\n", json.c_str());
  MPI_Finalize();
  return 0;
}
