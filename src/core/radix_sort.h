#pragma once
// Stable sorting of indices by 64-bit keys, for the grids and batches that sort millions of
// items by a packed key (the photon map's cells, a ray batch's coherence order).

#include <cstdint>
#include <span>
#include <vector>

namespace lanes {

/// Fills *order with 0 .. keys.size() − 1 sorted by keys[i], stably (equal keys keep index
/// order), so the result depends only on the keys. A least-significant-digit radix sort: as
/// many passes as the largest key has digits (16 bits each for large inputs, 11 for small).
void SortIndicesByKey(std::span<const uint64_t> keys, std::vector<uint32_t>* order);

}  // namespace lanes
