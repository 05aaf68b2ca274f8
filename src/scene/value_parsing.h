#pragma once
// Parsing of the text in scene-file attribute values: numbers, number lists and booleans.
// Kept apart from the XML reader so that the rules (what counts as a number, which separators)
// live in one place and can be tested without XML. Functions report failure with a message and
// the offset of the offending part of the text, and never throw; the reader turns that offset
// into a line and column.
//
// The rules:
// - Numbers are decimal floating point as in C (`1`, `-2.5`, `.5`, `3e-2`), with an optional
//   leading '+'; the whole token must be a number. Parsing ignores the C locale, so a scene
//   reads the same on a machine whose locale uses a decimal comma.
// - Non-finite values (`nan`, `inf`, or a number beyond float range) are rejected: a NaN field
//   of view or an infinite radius is never what the author meant and would only surface later as
//   a black image. Numbers too small for a float become 0 (or a denormal), as strtof does.
// - Integers are whole numbers within int range. `3`, `+3` and `-3` are integers, and so are
//   `3.0` and `1e3` (their value is whole, so the intent is unambiguous); `3.5` is not.
// - Lists separate numbers by commas and/or whitespace, any number of them, as Nori's tokenizer
//   does: "1, 2, 3", "1 2 3" and "1,2,,3" all give the numbers 1 2 3 (the last gives 3).
// - Booleans are `true` or `false`, in any letter case.
// Surrounding whitespace is ignored in every case.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/vec.h"

namespace lanes {

/// Why a value did not parse: a message ("'abc' is not a number") and the offset within the
/// parsed text of the part it is about (0 when about the whole value).
struct ValueError {
  std::string message;
  size_t offset = 0;
};

/// One number (or would-be number) in a list, and where it starts in the list's text.
struct ValueToken {
  std::string_view text;
  size_t offset = 0;
};

/// Whether `c` separates numbers in a list: a comma or XML whitespace.
constexpr bool IsValueSeparator(char c) {
  return c == ',' || c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

/// `text` without leading and trailing XML whitespace.
std::string_view TrimWhitespace(std::string_view text);

/// Splits a number list at runs of separators; empty tokens are dropped.
std::vector<ValueToken> SplitValueList(std::string_view text);

/// Parses one token (no separators) as a finite float. On failure sets *error (offset 0).
bool ParseFloatToken(std::string_view token, float* out, ValueError* error);

/// Parses a value holding exactly one finite float.
bool ParseFloatValue(std::string_view text, float* out, ValueError* error);

/// Parses a value holding exactly one whole number within int range.
bool ParseIntegerValue(std::string_view text, int* out, ValueError* error);

/// Parses `true` or `false`, case-insensitively.
bool ParseBooleanValue(std::string_view text, bool* out, ValueError* error);

/// Parses a list of exactly out.size() finite floats.
bool ParseFloatList(std::string_view text, std::span<float> out, ValueError* error);

/// Parses a list of exactly 3 finite floats (points, vectors, colors, transform arguments).
bool ParseVec3Value(std::string_view text, Vec3* out, ValueError* error);

}  // namespace lanes
