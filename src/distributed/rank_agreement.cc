#include "distributed/rank_agreement.h"

#include <cstdio>
#include <cstring>
#include <map>
#include <vector>

namespace lanes {
namespace {

/// "rank 3" or "ranks 0, 2, 5".
std::string RankList(const std::vector<int>& ranks) {
  std::string s = ranks.size() == 1 ? "rank " : "ranks ";
  for (size_t i = 0; i < ranks.size(); ++i) s += (i ? ", " : "") + std::to_string(ranks[i]);
  return s;
}

std::string Hex(uint64_t v) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

}  // namespace

std::string RankDisagreement(const MpiWorld& world, const std::string& my_error, uint64_t input_hash) {
  // Each rank sends [hash, failed, message].
  std::vector<std::byte> mine(sizeof input_hash + 1 + my_error.size());
  std::memcpy(mine.data(), &input_hash, sizeof input_hash);
  mine[sizeof input_hash] = std::byte(my_error.empty() ? 0 : 1);
  std::memcpy(mine.data() + sizeof input_hash + 1, my_error.data(), my_error.size());
  const std::vector<std::vector<std::byte>> all = world.AllGather(mine);

  std::map<std::string, std::vector<int>> failures;  // message -> ranks
  std::map<uint64_t, std::vector<int>> hashes;
  for (int r = 0; r < int(all.size()); ++r) {
    uint64_t hash = 0;
    std::memcpy(&hash, all[r].data(), sizeof hash);
    const char* text = reinterpret_cast<const char*>(all[r].data()) + sizeof hash + 1;
    if (all[r][sizeof hash] != std::byte(0))
      failures[std::string(text, all[r].size() - sizeof hash - 1)].push_back(r);
    else
      hashes[hash].push_back(r);
  }
  std::string message;
  for (const auto& [text, ranks] : failures)
    message += (message.empty() ? "" : "\n") + RankList(ranks) + " of " + std::to_string(world.size()) +
               " failed to load the scene: " + text;
  if (message.empty() && hashes.size() > 1) {
    message = "the ranks loaded different scenes (the hash of the files each one read):";
    for (const auto& [hash, ranks] : hashes) message += "\n  " + RankList(ranks) + ": " + Hex(hash);
    message += "\nevery rank must read the same scene files: use a shared file system or copy the scene to every node";
  }
  return message;
}

}  // namespace lanes
