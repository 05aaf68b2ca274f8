#pragma once
// Refusing work that cannot fit in memory before allocating it, so that a typo in an image
// size or a corrupt mesh gets a clear message instead of an out-of-memory kill minutes later.

#include <cstdint>
#include <string>

#include "core/error.h"

namespace lanes {

/// The environment variable that lowers the budget: a byte count with an optional K, M, G
/// or T suffix (powers of 1024), e.g. LANES_MEMORY_LIMIT=2G. For shared machines and tests.
inline constexpr const char* kMemoryLimitVariable = "LANES_MEMORY_LIMIT";

/// Bytes this process can expect to use: the smallest of physical memory (sysconf), the
/// address-space and data-segment rlimits, the cgroup v2 memory.max of this process, and
/// LANES_MEMORY_LIMIT when set. The system figures are read once; the variable on each call
/// (tests change it).
/// Throws Error for a LANES_MEMORY_LIMIT that is not a byte count.
uint64_t MemoryBudgetBytes();

/// Throws Error at `where`, "<what> needs about X of memory, more than the Y available ...",
/// when `bytes` exceeds MemoryBudgetBytes().
void CheckFitsInMemory(uint64_t bytes, const std::string& what, const SourceLocation& where);
/// The same for work that belongs to no one input file (the message starts with `what`).
void CheckFitsInMemory(uint64_t bytes, const std::string& what);

/// "1.5 GiB", "12.0 MiB", "512 bytes".
std::string FormatBytes(uint64_t bytes);

/// a * b, saturating at UINT64_MAX instead of wrapping (estimates from untrusted counts).
inline uint64_t SaturatingMul(uint64_t a, uint64_t b) {
  uint64_t r;
  return __builtin_mul_overflow(a, b, &r) ? UINT64_MAX : r;
}
inline uint64_t SaturatingAdd(uint64_t a, uint64_t b) {
  uint64_t r;
  return __builtin_add_overflow(a, b, &r) ? UINT64_MAX : r;
}

}  // namespace lanes
