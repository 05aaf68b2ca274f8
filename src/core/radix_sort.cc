#include "core/radix_sort.h"

#include <algorithm>

namespace lanes {

void SortIndicesByKey(std::span<const uint64_t> keys, std::vector<uint32_t>* order) {
  const size_t n = keys.size();
  order->resize(n);
  for (size_t i = 0; i < n; ++i) (*order)[i] = uint32_t(i);
  uint64_t max_key = 0;
  for (uint64_t k : keys) max_key = std::max(max_key, k);
  // Wide digits pay for their larger count table only on large inputs.
  const int digit_bits = n >= (size_t(1) << 16) ? 16 : 11;
  const uint64_t mask = (uint64_t(1) << digit_bits) - 1;
  std::vector<uint32_t> scratch(n);
  std::vector<uint32_t> count(size_t(1) << digit_bits);
  for (int shift = 0; shift < 64 && (max_key >> shift) != 0; shift += digit_bits) {
    std::fill(count.begin(), count.end(), 0u);
    for (uint32_t i : *order) ++count[(keys[i] >> shift) & mask];
    uint32_t sum = 0;
    for (uint32_t& c : count) {
      const uint32_t here = c;
      c = sum;
      sum += here;
    }
    for (uint32_t i : *order) scratch[count[(keys[i] >> shift) & mask]++] = i;
    order->swap(scratch);
  }
}

}  // namespace lanes
