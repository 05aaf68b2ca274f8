#pragma once
// The header of a PLY (Stanford polygon) file: its format, and the elements and properties
// that describe the body's records (Turk's PLY description, as Stanford's scans use it).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace lanes {

/// The scalar types a PLY property may have, under either of their names ("uchar", "uint8").
enum class PlyType : uint8_t { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

/// Bytes one value of `type` takes in a binary body.
size_t PlyTypeSize(PlyType type);
/// True for the integer types.
bool PlyTypeIsInteger(PlyType type);

/// One property of an element: a scalar, or a list (a count, then that many values).
struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;  ///< lists only: the type of the leading count
  PlyType type = PlyType::kFloat32;      ///< the scalar's type, or each list entry's
};

/// One element of the header: `count` records, each holding `properties` in order.
struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
  int line = 0;  ///< header line declaring it, for messages

  /// The index of the property called `name`, or -1.
  int Find(std::string_view property) const;
  /// True when no property is a list, so every record has the same size.
  bool FixedSize() const;
  /// Bytes of one record in a binary body when FixedSize().
  size_t RecordBytes() const;
};

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  size_t body_offset = 0;  ///< the first byte after the end_header line
  int body_line = 0;       ///< the 1-based line the body starts on (ascii messages)

  /// The element called `name`, or nullptr.
  const PlyElement* Find(std::string_view name) const;
};

/// Parses the header at the start of `data`. Throws Error with path:line and what was wrong
/// for a missing "ply" magic line, an unknown format or type, a property outside an element,
/// a malformed count, a duplicate element or property, or a missing end_header.
PlyHeader ParsePlyHeader(std::string_view data, const std::string& path);

}  // namespace lanes
