#pragma once
// Small helpers for parsing command-line values strictly.

#include <cstdint>
#include <string>

namespace lanes {

/// A command-line mistake: printed with the usage hint, exit status 2.
struct UsageError {
  std::string message;
};

/// Parses a whole decimal integer in [lo, hi] for option `option`, or throws UsageError.
int64_t ParseIntegerOption(const std::string& option, const std::string& text, int64_t lo, int64_t hi);
/// Parses an unsigned 64-bit integer, or throws UsageError.
uint64_t ParseSeedOption(const std::string& option, const std::string& text);

}  // namespace lanes
