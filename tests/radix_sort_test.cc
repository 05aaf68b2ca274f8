// SortIndicesByKey against std::stable_sort, on both digit widths (small and large inputs),
// keys with many ties and keys using all 64 bits.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "core/radix_sort.h"
#include "core/rng.h"

namespace lanes {
namespace {

TEST(RadixSort, MatchesAStableSortOfTheIndices) {
  Pcg32 rng(4, 9);
  for (size_t n : {size_t(0), size_t(1), size_t(1000), size_t(70000)}) {
    for (int wide : {0, 1}) {
      std::vector<uint64_t> keys(n);
      for (uint64_t& k : keys)
        k = wide ? (uint64_t(rng.NextU32()) << 32 | rng.NextU32()) : uint64_t(rng.NextU32() % 97);  // ties
      std::vector<uint32_t> want(n);
      std::iota(want.begin(), want.end(), 0u);
      std::stable_sort(want.begin(), want.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
      std::vector<uint32_t> got;
      SortIndicesByKey(keys, &got);
      EXPECT_EQ(got, want) << "n " << n << " wide " << wide;
    }
  }
}

}  // namespace
}  // namespace lanes
