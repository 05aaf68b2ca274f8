#pragma once
// Checks tinyobjloader does not do: it silently reads "nan", "abc" or a missing coordinate as 0.

#include <string>
#include <string_view>
#include <vector>

namespace lanes {

/// What the scan learnt about the text besides its validity.
struct ObjTextSummary {
  /// Some face uses a negative (relative) index, so the file cannot be parsed in pieces.
  bool has_relative_indices = false;
  /// Records by kind, and face corners (the index groups on f lines), so that the memory a
  /// parse will need is known before it starts.
  uint64_t positions = 0, normals = 0, texcoords = 0, faces = 0, corners = 0;
};

/// Scans OBJ text for binary content and for v/vn/vt records whose numbers are missing,
/// malformed or non-finite. Throws Error with file:line and what was wrong.
ObjTextSummary ValidateObjText(std::string_view text, const std::string& path);

/// The 1-based line of the face record number `face` (0-based, in file order, as
/// ValidateObjText counts them), or 0 if there are fewer faces. For messages only: a scan.
int LineOfFace(std::string_view text, uint64_t face);

/// Byte offsets that split text into about `pieces` parts at line starts: {0, ..., size}.
std::vector<size_t> SplitAtLines(std::string_view text, size_t pieces);

}  // namespace lanes
