#pragma once
// The processes that share one render: this process alone, or one rank of an MPI job
// (src/distributed). Work that must come out the same on every rank (the photon map) splits
// itself by rank and gathers the pieces through this interface, so the render layer never
// names MPI.

#include <cstddef>
#include <span>
#include <vector>

namespace lanes {

class RankGroup {
 public:
  virtual ~RankGroup() = default;
  /// This process's rank, 0 .. size() − 1.
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// Every rank's `mine`, indexed by rank, on every rank. A collective: all ranks call it
  /// together, from the thread that owns the group.
  virtual std::vector<std::vector<std::byte>> AllGather(std::span<const std::byte> mine) const = 0;
};

/// The group of one: rank 0 of 1, and AllGather hands back what it was given.
class LoneProcess final : public RankGroup {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::vector<std::vector<std::byte>> AllGather(std::span<const std::byte> mine) const override {
    return {std::vector<std::byte>(mine.begin(), mine.end())};
  }
};

}  // namespace lanes
