#pragma once
// Where things are in a scene file parsed in place by pugixml: byte offsets of elements,
// attribute names and attribute values turned into file:line:column, for both scene dialects'
// readers (Nori's and Mitsuba 3's).

#include <cstddef>
#include <pugixml.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace lanes {

/// Maps byte offsets in a text to 1-based line and column. Columns count code points (UTF-8
/// continuation bytes are skipped), which is what editors show.
class LineIndex {
 public:
  explicit LineIndex(std::string_view text);
  /// The line and column of byte `offset` (clamped to the text), in `file`.
  SourceLocation Locate(size_t offset, const std::string& file) const;

 private:
  std::string_view text_;
  std::vector<size_t> line_starts_;
};

/// Locations in one file whose text was copied into `buffer` and parsed there in place, so that
/// every name and value pugixml returns points at its original offset (attributes have no
/// offset of their own in pugixml's API).
class XmlPositions {
 public:
  /// text: the original file text; buffer: the copy pugixml parsed in place (same length).
  XmlPositions(std::string_view text, const std::vector<char>* buffer, std::string path);

  const std::string& path() const { return path_; }
  /// Byte offset `offset` of the text.
  SourceLocation At(size_t offset) const { return lines_.Locate(offset, path_); }
  /// An element's '<' (or a text node's start).
  SourceLocation At(pugi::xml_node node) const;
  /// The attribute's name.
  SourceLocation AtName(pugi::xml_attribute attr, pugi::xml_node owner) const;
  /// The character `offset_in_value` into the attribute's value. Exact only when pugixml did
  /// not rewrite the value (entities, CR LF); otherwise the value's start.
  SourceLocation AtValue(pugi::xml_attribute attr, pugi::xml_node owner,
                         size_t offset_in_value = 0) const;

 private:
  // Offset of a pointer into the parse buffer, or -1 when pugixml did not point into it (an
  // empty value may be a shared static string).
  ptrdiff_t BufferOffset(const char* p) const;

  std::string_view text_;
  const std::vector<char>* buffer_;
  std::string path_;
  LineIndex lines_;
};

}  // namespace lanes
