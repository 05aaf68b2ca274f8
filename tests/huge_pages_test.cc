// The huge-page allocation policy: large blocks 2 MiB-aligned (so whole huge pages lie inside
// them), small ones cache-line aligned, for HugePageAllocator and the global operator new.
#include "core/huge_pages.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

namespace lanes {
namespace {

constexpr uintptr_t kHugePage = uintptr_t{2} << 20;

uintptr_t Address(const void* p) { return reinterpret_cast<uintptr_t>(p); }

TEST(HugePages, LargeBlocksAreHugePageAligned) {
  for (size_t bytes : {kHugePageThreshold, size_t{3} << 20, size_t{64} << 20}) {
    void* p = AllocateHugePageAware(bytes);
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(Address(p) % kHugePage, 0u) << bytes;
    static_cast<char*>(p)[bytes - 1] = 1;  // the whole block is usable
    std::free(p);
  }
}

TEST(HugePages, SmallBlocksKeepTheirAlignment) {
  for (size_t bytes : {size_t{0}, size_t{1}, size_t{100}, kHugePageThreshold - 1}) {
    void* p = AllocateHugePageAware(bytes, 64);
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(Address(p) % 64, 0u) << bytes;
    std::free(p);
  }
  EXPECT_EQ(AllocateHugePageAware(size_t(-1) - 4096), nullptr);
}

TEST(HugePages, VectorStorage) {
  HugePageVector<float> big(1 << 20, 1.5f);  // 4 MiB
  EXPECT_EQ(Address(big.data()) % kHugePage, 0u);
  EXPECT_EQ(big[12345], 1.5f);  // value-initialised as with std::allocator
  HugePageVector<uint32_t> small(10);
  EXPECT_EQ(Address(small.data()) % 64, 0u);
  EXPECT_EQ(small[9], 0u);
  EXPECT_THROW(small.reserve(small.max_size() / 2 + 1), std::bad_alloc);  // no such memory
}

// lanes replaces operator new with the same policy (not in sanitizer builds, whose own
// operator new does the checking), so libraries' large blocks get huge pages too.
TEST(HugePages, GlobalOperatorNewUsesThePolicy) {
  if (!kReplacesGlobalNew) GTEST_SKIP() << "sanitizer build: operator new is the sanitizer's";
  std::unique_ptr<char[]> big(new char[size_t{5} << 20]);
  EXPECT_EQ(Address(big.get()) % kHugePage, 0u);
  std::vector<double> v(size_t{1} << 18);  // 2 MiB through std::allocator
  EXPECT_EQ(Address(v.data()) % kHugePage, 0u);
}

}  // namespace
}  // namespace lanes
