#pragma once
// A flat JSON object of named numbers and strings, in insertion order.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace lanes {

class JsonObject {
 public:
  void Add(const std::string& key, double value);
  void Add(const std::string& key, uint64_t value);
  void Add(const std::string& key, int value) { Add(key, uint64_t(value < 0 ? 0 : value)); }
  void Add(const std::string& key, const std::string& value);
  void Add(const std::string& key, const char* value) { Add(key, std::string(value)); }
  /// One line: {"key": value, ...}
  std::string ToString() const;

 private:
  std::vector<std::pair<std::string, std::string>> fields_;  // key, encoded value
};

}  // namespace lanes
