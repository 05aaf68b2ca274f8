#pragma once

namespace lanes {

/// Restarts this process once with glibc's malloc set to advise transparent huge pages
/// (GLIBC_TUNABLES glibc.malloc.hugetlb=1, glibc 2.35 and later), unless that is already set.
/// Parsing a mesh touches hundreds of MiB of fresh heap, and on these VMs the first touch of
/// a 4 KiB page costs about 10 µs: the dragon's load took 450 ms with 4 KiB pages, 310 ms with
/// huge pages. Tunables are read only at process start, hence the exec. Returns (doing
/// nothing) where the setting is present, cannot be made, or under a sanitizer's allocator.
void ReexecWithHugePageMalloc(char** argv);

}  // namespace lanes
