#pragma once
// Big fresh buffers backed by transparent huge pages. On these VMs the first touch of a 4 KiB
// page costs about 10 µs, so zero-filling a 9 MiB film took 30 ms; a 2 MiB huge page costs one
// fault, and the same fill takes 1 ms. Where the kernel has huge pages off, nothing changes.

#include <cstddef>
#include <vector>

namespace lanes {

/// Asks the kernel to back the whole 2 MiB pages inside [data, data + bytes) with transparent
/// huge pages when they are first touched. Only worth it before that first touch; a no-op
/// below 2 MiB or where the kernel refuses.
void AdviseHugePages(void* data, size_t bytes);

/// v.reserve(n), and the new storage advised for huge pages before anything touches it: call
/// it on an empty vector, then resize or assign. Costs nothing if v already has the room.
template <typename T>
void ReserveHugePages(std::vector<T>& v, size_t n) {
  if (v.capacity() >= n) return;
  v.reserve(n);
  AdviseHugePages(v.data(), n * sizeof(T));
}

}  // namespace lanes
