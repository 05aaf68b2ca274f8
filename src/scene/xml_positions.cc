#include "scene/xml_positions.h"

#include <algorithm>
#include <cstring>

namespace lanes {

LineIndex::LineIndex(std::string_view text) : text_(text) {
  line_starts_.push_back(0);
  for (size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') line_starts_.push_back(i + 1);
}

SourceLocation LineIndex::Locate(size_t offset, const std::string& file) const {
  offset = std::min(offset, text_.size());
  auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  size_t line = static_cast<size_t>(it - line_starts_.begin());  // 1-based
  size_t start = *(it - 1);
  // A byte-order mark is invisible in editors, so it takes no column.
  if (start == 0 && text_.substr(0, 3) == "\xEF\xBB\xBF" && offset >= 3) start = 3;
  int column = 1;
  for (size_t i = start; i < offset; ++i)
    if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++column;
  return {file, static_cast<int>(line), column};
}

XmlPositions::XmlPositions(std::string_view text, const std::vector<char>* buffer, std::string path)
    : text_(text), buffer_(buffer), path_(std::move(path)), lines_(text) {}

ptrdiff_t XmlPositions::BufferOffset(const char* p) const {
  if (p < buffer_->data() || p > buffer_->data() + buffer_->size()) return -1;
  return p - buffer_->data();
}

SourceLocation XmlPositions::At(pugi::xml_node node) const {
  // pugixml's offset is that of the name after the '<'.
  ptrdiff_t offset = node.offset_debug();
  if (offset < 0) return SourceLocation{path_};
  if (node.type() == pugi::node_element && offset > 0 && text_[offset - 1] == '<') --offset;
  return At(static_cast<size_t>(offset));
}

SourceLocation XmlPositions::AtName(pugi::xml_attribute attr, pugi::xml_node owner) const {
  ptrdiff_t offset = BufferOffset(attr.name());
  return offset < 0 ? At(owner) : At(static_cast<size_t>(offset));
}

SourceLocation XmlPositions::AtValue(pugi::xml_attribute attr, pugi::xml_node owner,
                                     size_t offset_in_value) const {
  ptrdiff_t start = BufferOffset(attr.value());
  if (start < 0) return At(owner);
  size_t begin = static_cast<size_t>(start);
  if (offset_in_value > 0 && begin > 0) {
    char quote = text_[begin - 1];
    size_t end = text_.find(quote, begin);
    if (end != std::string_view::npos && end - begin == std::strlen(attr.value()))
      begin += offset_in_value;
  }
  return At(begin);
}

}  // namespace lanes
