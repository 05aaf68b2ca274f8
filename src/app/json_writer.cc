#include "app/json_writer.h"

#include <cmath>
#include <cstdio>

namespace lanes {
namespace {

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') { out += '\\'; out += c; }
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else out += c;
  }
  return out + "\"";
}

}  // namespace

void JsonObject::Add(const std::string& key, double value) {
  if (!std::isfinite(value)) { fields_.emplace_back(key, "null"); return; }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  fields_.emplace_back(key, buf);
}

void JsonObject::Add(const std::string& key, uint64_t value) { fields_.emplace_back(key, std::to_string(value)); }
void JsonObject::Add(const std::string& key, const std::string& value) { fields_.emplace_back(key, Quote(value)); }

void JsonObject::Add(const std::string& key, const std::vector<JsonObject>& objects) {
  std::string array = "[";
  for (size_t i = 0; i < objects.size(); ++i) array += (i ? ", " : "") + objects[i].ToString();
  fields_.emplace_back(key, array + "]");
}

std::string JsonObject::ToString() const {
  std::string out = "{";
  for (size_t i = 0; i < fields_.size(); ++i)
    out += (i ? ", " : "") + Quote(fields_[i].first) + ": " + fields_[i].second;
  return out + "}";
}

}  // namespace lanes
