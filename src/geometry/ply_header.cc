#include "geometry/ply_header.h"

#include <algorithm>
#include <charconv>

#include "core/error.h"

namespace lanes {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/// The words of one header line.
std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsBlank(line[i])) ++i;
    size_t end = i;
    while (end < line.size() && !IsBlank(line[end])) ++end;
    if (end > i) words.push_back(line.substr(i, end - i));
    i = end;
  }
  return words;
}

bool ParseType(std::string_view word, PlyType* type) {
  struct Name {
    const char* a;
    const char* b;
    PlyType type;
  };
  static constexpr Name kNames[] = {
      {"char", "int8", PlyType::kInt8},       {"uchar", "uint8", PlyType::kUint8},
      {"short", "int16", PlyType::kInt16},    {"ushort", "uint16", PlyType::kUint16},
      {"int", "int32", PlyType::kInt32},      {"uint", "uint32", PlyType::kUint32},
      {"float", "float32", PlyType::kFloat32}, {"double", "float64", PlyType::kFloat64},
  };
  for (const Name& n : kNames) {
    if (word == n.a || word == n.b) {
      *type = n.type;
      return true;
    }
  }
  return false;
}

}  // namespace

size_t PlyTypeSize(PlyType type) {
  switch (type) {
    case PlyType::kInt8: case PlyType::kUint8: return 1;
    case PlyType::kInt16: case PlyType::kUint16: return 2;
    case PlyType::kInt32: case PlyType::kUint32: case PlyType::kFloat32: return 4;
    case PlyType::kFloat64: return 8;
  }
  return 0;
}

bool PlyTypeIsInteger(PlyType type) { return type != PlyType::kFloat32 && type != PlyType::kFloat64; }

int PlyElement::Find(std::string_view property) const {
  for (size_t i = 0; i < properties.size(); ++i)
    if (properties[i].name == property) return int(i);
  return -1;
}

bool PlyElement::FixedSize() const {
  for (const PlyProperty& p : properties)
    if (p.is_list) return false;
  return true;
}

size_t PlyElement::RecordBytes() const {
  size_t bytes = 0;
  for (const PlyProperty& p : properties) bytes += PlyTypeSize(p.type);
  return bytes;
}

const PlyElement* PlyHeader::Find(std::string_view name) const {
  for (const PlyElement& e : elements)
    if (e.name == name) return &e;
  return nullptr;
}

PlyHeader ParsePlyHeader(std::string_view data, const std::string& path) {
  PlyHeader header;
  bool have_format = false;
  size_t pos = 0;
  for (int line_number = 1;; ++line_number) {
    const SourceLocation where{path, line_number};
    if (pos >= data.size())
      throw Error(where, "PLY header has no end_header line (truncated file?)");
    size_t nl = data.find('\n', pos);
    if (nl == std::string_view::npos) nl = data.size();
    std::string_view line = data.substr(pos, nl - pos);
    pos = nl + 1;
    if (line_number == 1) {
      if (line != "ply" && line != "ply\r") throw Error(where, "not a PLY file (the first line is not 'ply')");
      continue;
    }
    if (line.find('\0') != std::string_view::npos) throw Error(where, "PLY header contains a NUL byte");
    const std::vector<std::string_view> w = Words(line);
    if (w.empty()) continue;
    const std::string_view keyword = w[0];
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      if (w.size() != 1) throw Error(where, "unexpected words after end_header");
      if (!have_format) throw Error(where, "PLY header has no format line");
      header.body_offset = std::min(pos, data.size());
      header.body_line = line_number + 1;
      return header;
    }
    if (keyword == "format") {
      if (have_format) throw Error(where, "PLY header has two format lines");
      if (w.size() != 3) throw Error(where, "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
      if (w[1] == "ascii") header.format = PlyFormat::kAscii;
      else if (w[1] == "binary_little_endian") header.format = PlyFormat::kBinaryLittleEndian;
      else if (w[1] == "binary_big_endian") header.format = PlyFormat::kBinaryBigEndian;
      else throw Error(where, "unknown PLY format '" + std::string(w[1]) + "'");
      if (w[2] != "1.0" && w[2] != "1") throw Error(where, "unsupported PLY version '" + std::string(w[2]) + "'");
      have_format = true;
    } else if (keyword == "element") {
      if (w.size() != 3) throw Error(where, "expected 'element <name> <count>'");
      PlyElement element;
      element.name = std::string(w[1]);
      element.line = line_number;
      auto [end, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), element.count);
      if (ec != std::errc() || end != w[2].data() + w[2].size())
        throw Error(where, "element '" + element.name + "' has a malformed count '" + std::string(w[2]) + "'");
      if (header.Find(element.name)) throw Error(where, "element '" + element.name + "' is declared twice");
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) throw Error(where, "property before any element");
      PlyElement& element = header.elements.back();
      PlyProperty property;
      size_t name_word = 2;
      if (w.size() >= 2 && w[1] == "list") {
        if (w.size() != 5) throw Error(where, "expected 'property list <count type> <type> <name>'");
        property.is_list = true;
        if (!ParseType(w[2], &property.count_type) || !PlyTypeIsInteger(property.count_type))
          throw Error(where, "list count type must be an integer type, got '" + std::string(w[2]) + "'");
        if (!ParseType(w[3], &property.type)) throw Error(where, "unknown property type '" + std::string(w[3]) + "'");
        name_word = 4;
      } else {
        if (w.size() != 3) throw Error(where, "expected 'property <type> <name>'");
        if (!ParseType(w[1], &property.type)) throw Error(where, "unknown property type '" + std::string(w[1]) + "'");
      }
      property.name = std::string(w[name_word]);
      if (element.Find(property.name) >= 0)
        throw Error(where, "element '" + element.name + "' has two properties named '" + property.name + "'");
      element.properties.push_back(std::move(property));
    } else {
      throw Error(where, "unknown PLY header line '" + std::string(keyword) + "'");
    }
  }
}

}  // namespace lanes
