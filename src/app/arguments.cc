#include "app/arguments.h"

#include <charconv>

namespace lanes {

int64_t ParseIntegerOption(const std::string& option, const std::string& text, int64_t lo, int64_t hi) {
  int64_t value = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty())
    throw UsageError{option + " expects a whole number, got '" + text + "'"};
  if (value < lo || value > hi)
    throw UsageError{option + " must be between " + std::to_string(lo) + " and " + std::to_string(hi) +
                     ", got " + text};
  return value;
}

uint64_t ParseSeedOption(const std::string& option, const std::string& text) {
  uint64_t value = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty())
    throw UsageError{option + " expects a non-negative whole number, got '" + text + "'"};
  return value;
}

}  // namespace lanes
