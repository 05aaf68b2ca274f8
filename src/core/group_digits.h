#pragma once
// Whole numbers for people: 871306 -> "871,306".

#include <cstdint>
#include <string>

namespace lanes {

/// n in decimal with a comma between groups of three digits.
inline std::string GroupDigits(uint64_t n) {
  const std::string s = std::to_string(n);
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (i > 0 && (s.size() - i) % 3 == 0) out += ',';
    out += s[i];
  }
  return out;
}

}  // namespace lanes
