#pragma once
// Checks tinyobjloader does not do: it silently reads "nan", "abc" or a missing coordinate as 0.

#include <string>
#include <string_view>

namespace lanes {

/// Scans OBJ text for binary content and for v/vn/vt records whose numbers are missing,
/// malformed or non-finite. Throws Error with file:line and what was wrong.
void ValidateObjText(std::string_view text, const std::string& path);

}  // namespace lanes
