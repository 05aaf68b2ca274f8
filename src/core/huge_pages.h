#pragma once
// Large arrays backed by transparent huge pages. On virtual machines the first touch of each
// 4 KiB page is a costly fault (a nested page-table walk and a zeroed page); a 2 MiB huge page
// takes one fault where 4 KiB pages take 512. lanes' big arrays (mesh, tree, film) are written
// once right after allocation, so those faults are much of their cost. The kernel backs a
// range with huge pages on first touch when it is advised MADV_HUGEPAGE and whole 2 MiB pages
// lie inside it, hence the 2 MiB alignment. Embree's os_malloc does the same. Where the kernel
// has huge pages off, or refuses, the memory is ordinary and everything still works.
//
// huge_pages.cc also replaces the global operator new with the same policy, so that large
// blocks of libraries lanes cannot hand an allocator (tinyobjloader's parse buffers) get huge
// pages too. That replaces glibc's GLIBC_TUNABLES=glibc.malloc.hugetlb=1, which can be set only
// before the process starts.

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

// Sanitizers bring their own operator new, which keeps its checks only if it is not replaced.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define LANES_REPLACES_GLOBAL_NEW 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || __has_feature(thread_sanitizer)
#define LANES_REPLACES_GLOBAL_NEW 0
#endif
#endif
#if !defined(LANES_REPLACES_GLOBAL_NEW)
#define LANES_REPLACES_GLOBAL_NEW 1
#endif

namespace lanes {

/// Whether this build replaces the global operator new with the policy below.
inline constexpr bool kReplacesGlobalNew = LANES_REPLACES_GLOBAL_NEW;

/// Blocks of at least this many bytes are 2 MiB-aligned and advised for huge pages; smaller
/// ones would waste most of a huge page.
inline constexpr size_t kHugePageThreshold = size_t{1} << 20;

/// Asks the kernel to back the whole 2 MiB pages inside [data, data + bytes) with transparent
/// huge pages when they are first touched. Only worth it before that first touch; a no-op
/// below 2 MiB or where the kernel refuses.
void AdviseHugePages(void* data, size_t bytes);

/// malloc-compatible storage for `bytes` (release it with std::free): at least
/// kHugePageThreshold bytes come 2 MiB-aligned, rounded up to whole huge pages and advised;
/// smaller blocks are aligned to `small_align` (a power of two, 0 for malloc's own).
/// Returns nullptr when out of memory.
void* AllocateHugePageAware(size_t bytes, size_t small_align = 0) noexcept;

/// A standard allocator over AllocateHugePageAware for the big arrays of a scene: a mesh's
/// coordinates and indices, a tree's nodes and leaves, a film's sums. Small blocks are
/// 64-byte (cache line) aligned.
template <typename T>
struct HugePageAllocator {
  using value_type = T;

  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(size_t n) {
    if (n > size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    void* p = AllocateHugePageAware(n * sizeof(T), kCacheLine);
    if (p == nullptr) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t) { std::free(p); }

  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }

 private:
  static constexpr size_t kCacheLine = 64;
};

/// A vector whose large storage lies on huge pages.
template <typename T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace lanes
