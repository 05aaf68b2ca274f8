#include "core/huge_pages.h"

#if defined(__linux__)
#include <malloc.h>
#include <sys/mman.h>
#endif

#include <cstdint>
#include <cstdlib>
#include <new>

namespace lanes {
namespace {

constexpr size_t kHugePage = size_t{2} << 20;

}  // namespace

void AdviseHugePages(void* data, size_t bytes) {
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + kHugePage - 1) & ~(kHugePage - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(kHugePage - 1);
  if (end <= begin) return;
#if defined(MADV_HUGEPAGE)
  // A refusal (huge pages off, an old kernel) leaves ordinary pages, which is still correct.
  (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

void* AllocateHugePageAware(size_t bytes, size_t small_align) noexcept {
  if (bytes >= kHugePageThreshold) {
    if (bytes > size_t(-1) - kHugePage) return nullptr;
    // aligned_alloc wants a multiple of the alignment; whole huge pages also keep the block's
    // tail off a huge page shared with unrelated data.
    const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (p != nullptr) AdviseHugePages(p, rounded);
    return p;
  }
  if (small_align == 0) return std::malloc(bytes == 0 ? 1 : bytes);
  const size_t rounded = bytes == 0 ? small_align : (bytes + small_align - 1) / small_align * small_align;
  return std::aligned_alloc(small_align, rounded);
}

}  // namespace lanes

// The replaceable global allocation functions ([replacement.functions]) with the policy above,
// for every binary that links lanes' core. The nothrow and array forms of libstdc++ call
// these; the aligned forms use aligned_alloc and free, which mix with them.
#if LANES_REPLACES_GLOBAL_NEW
namespace {

void* GlobalNew(size_t bytes) {
  for (;;) {
    if (void* p = lanes::AllocateHugePageAware(bytes)) return p;
    // The standard's contract: call the new-handler until it frees memory, or throw.
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

// glibc raises its mmap threshold each time a large mapped block is freed (up to 32 MiB), so
// once the OBJ loader's big temporaries are gone, later large blocks come from the brk heap
// instead of fresh mappings; the build and render phases of the yardstick scene then ran
// slower. Setting the threshold explicitly (its default value) turns that adjustment off
// (mallopt(3)), so every large block stays a mapping the policy above governs.
#if defined(__GLIBC__)
[[maybe_unused]] const bool kFixedMmapThreshold = mallopt(M_MMAP_THRESHOLD, 128 * 1024) != 0;
#endif

}  // namespace

void* operator new(size_t bytes) { return GlobalNew(bytes); }
void* operator new[](size_t bytes) { return GlobalNew(bytes); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }
#endif
