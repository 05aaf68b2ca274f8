#include "geometry/obj_validation.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/blocked_range.h>

#include "core/error.h"

namespace lanes {
namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// Checks one line; returns an empty string if fine, else what was wrong. Counts the line's
/// record in *summary and sets its has_relative_indices if the line is a face with a negative
/// index.
std::string CheckLine(std::string_view line, ObjTextSummary* summary) {
  size_t i = 0;
  while (i < line.size() && IsSpace(line[i])) ++i;
  if (i + 1 < line.size() && line[i] == 'f' && IsSpace(line[i + 1])) {
    if (line.find('-', i) != std::string_view::npos) summary->has_relative_indices = true;
    ++summary->faces;
    for (size_t k = i + 1; k < line.size() && line[k] != '#'; ++k)
      summary->corners += !IsSpace(line[k]) && IsSpace(line[k - 1]);
    return {};
  }
  if (i >= line.size() || line[i] != 'v') return {};
  size_t keyword_end = i + 1;
  while (keyword_end < line.size() && !IsSpace(line[keyword_end])) ++keyword_end;
  std::string_view keyword = line.substr(i, keyword_end - i);
  int min_count = 0, max_count = 0;
  if (keyword == "v") { min_count = 3; max_count = 7; ++summary->positions; }  // x y z [w] or x y z r g b
  else if (keyword == "vn") { min_count = 3; max_count = 3; ++summary->normals; }
  else if (keyword == "vt") { min_count = 1; max_count = 3; ++summary->texcoords; }
  else return {};  // vp and others: not used
  int count = 0;
  i = keyword_end;
  while (true) {
    while (i < line.size() && IsSpace(line[i])) ++i;
    if (i >= line.size() || line[i] == '#') break;
    size_t end = i;
    while (end < line.size() && !IsSpace(line[end]) && line[end] != '#') ++end;
    std::string_view token = line.substr(i, end - i);
    float value = 0;
    const char* first = token.data();
    if (*first == '+') ++first;  // from_chars does not take a leading '+'
    auto [ptr, ec] = std::from_chars(first, token.data() + token.size(), value);
    if (ec == std::errc::result_out_of_range)
      return "'" + std::string(keyword) + "' number '" + std::string(token) + "' is out of float range";
    if (ec != std::errc() || ptr != token.data() + token.size())
      return "'" + std::string(keyword) + "' expects numbers, got '" + std::string(token) + "'";
    if (!std::isfinite(value))
      return "'" + std::string(keyword) + "' has a non-finite number '" + std::string(token) + "'";
    ++count;
    i = end;
  }
  if (count < min_count || count > max_count)
    return "'" + std::string(keyword) + "' expects " + std::to_string(min_count) +
           (min_count == max_count ? "" : " to " + std::to_string(max_count)) + " numbers, got " +
           std::to_string(count);
  return {};
}

}  // namespace

int LineOfFace(std::string_view text, uint64_t face) {
  int line = 1;
  for (size_t pos = 0; pos < text.size(); ++line) {
    const size_t nl = std::min(text.find('\n', pos), text.size());
    ObjTextSummary counts;
    CheckLine(text.substr(pos, nl - pos), &counts);
    if (counts.faces == 1 && face-- == 0) return line;
    pos = nl + 1;
  }
  return 0;
}

std::vector<size_t> SplitAtLines(std::string_view text, size_t pieces) {
  const size_t step = std::max<size_t>(1, text.size() / std::max<size_t>(1, pieces));
  std::vector<size_t> starts{0};
  for (size_t pos = step; pos < text.size();) {
    size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos || nl + 1 >= text.size()) break;
    starts.push_back(nl + 1);
    pos = nl + 1 + step;
  }
  starts.push_back(text.size());
  return starts;
}

ObjTextSummary ValidateObjText(std::string_view text, const std::string& path) {
  if (text.find('\0') != std::string_view::npos)
    throw Error(SourceLocation{path}, "not a text OBJ file (it contains NUL bytes)");

  // Scan 1 MiB pieces in parallel; report the first bad line.
  const std::vector<size_t> starts = SplitAtLines(text, text.size() >> 20);
  const size_t chunks = starts.size() - 1;
  std::vector<size_t> bad_offset(chunks, std::string_view::npos);
  std::vector<std::string> bad_message(chunks);
  std::vector<ObjTextSummary> counts(chunks);
  tbb::parallel_for(size_t(0), chunks, [&](size_t c) {
    size_t pos = starts[c];
    while (pos < starts[c + 1]) {
      size_t nl = text.find('\n', pos);
      size_t end = std::min(nl == std::string_view::npos ? text.size() : nl, starts[c + 1]);
      std::string message = CheckLine(text.substr(pos, end - pos), &counts[c]);
      if (!message.empty()) {
        bad_offset[c] = pos;
        bad_message[c] = std::move(message);
        return;
      }
      pos = end + 1;
    }
  });
  for (size_t c = 0; c < chunks; ++c) {
    if (bad_offset[c] == std::string_view::npos) continue;
    std::string_view before = text.substr(0, bad_offset[c]);
    int line = 1 + int(std::count(before.begin(), before.end(), '\n'));
    throw Error(SourceLocation{path, line}, bad_message[c]);
  }
  ObjTextSummary summary;
  for (const ObjTextSummary& c : counts) {
    summary.has_relative_indices |= c.has_relative_indices;
    summary.positions += c.positions;
    summary.normals += c.normals;
    summary.texcoords += c.texcoords;
    summary.faces += c.faces;
    summary.corners += c.corners;
  }
  return summary;
}

}  // namespace lanes
