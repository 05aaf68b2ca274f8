#pragma once
// A JSON object of named numbers, strings and arrays of objects, in insertion order.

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
  /// An array of objects (one per rank, say).
  void Add(const std::string& key, const std::vector<JsonObject>& objects);
  /// One line: {"key": value, ...}
  std::string ToString() const;

 private:
  std::vector<std::pair<std::string, std::string>> fields_;  // key, encoded value
};

}  // namespace lanes
