#include "scene/value_parsing.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace lanes {
namespace {

constexpr bool IsXmlWhitespace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::string Quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

// from_chars takes no leading '+', which people do write ("+0.5"); strip exactly one, so that
// "+-1" and "++1" stay malformed.
std::string_view StripPlus(std::string_view token) {
  if (token.size() >= 2 && token[0] == '+' && token[1] != '+' && token[1] != '-')
    token.remove_prefix(1);
  return token;
}

// Parses the whole token as a double; false if it is not a number at all. Out-of-range values
// come back as +-HUGE_VAL (overflow) or a value that rounds to 0 (underflow).
bool ParseDouble(std::string_view token, double* out) {
  std::string_view s = StripPlus(token);
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, *out);
  if (ptr != end || ec == std::errc::invalid_argument) return false;
  if (ec == std::errc::result_out_of_range) {
    // Beyond even double range, and from_chars does not say which way. Decide by the exponent's
    // sign, or without an exponent by whether the integer part is zero: only absurdly long
    // tokens reach here, so the rough rule costs nothing in practice.
    bool has_exponent = false, negative_exponent = false, integer_part_zero = true;
    bool in_integer_part = true;
    for (size_t i = 0; i < s.size(); ++i) {
      char c = s[i];
      if (c == 'e' || c == 'E') {
        has_exponent = true;
        negative_exponent = i + 1 < s.size() && s[i + 1] == '-';
        break;
      }
      if (c == '.') in_integer_part = false;
      if (in_integer_part && c >= '1' && c <= '9') integer_part_zero = false;
    }
    bool underflow = has_exponent ? negative_exponent : integer_part_zero;
    bool negative = s[0] == '-';
    *out = underflow ? (negative ? -0.0 : 0.0) : (negative ? -HUGE_VAL : HUGE_VAL);
  }
  return true;
}

}  // namespace

std::string_view TrimWhitespace(std::string_view text) {
  while (!text.empty() && IsXmlWhitespace(text.front())) text.remove_prefix(1);
  while (!text.empty() && IsXmlWhitespace(text.back())) text.remove_suffix(1);
  return text;
}

std::vector<ValueToken> SplitValueList(std::string_view text) {
  std::vector<ValueToken> tokens;
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && IsValueSeparator(text[i])) ++i;
    size_t start = i;
    while (i < text.size() && !IsValueSeparator(text[i])) ++i;
    if (i > start) tokens.push_back({text.substr(start, i - start), start});
  }
  return tokens;
}

bool ParseFloatToken(std::string_view token, float* out, ValueError* error) {
  *error = {};
  // Parse as float directly rather than through double, so that the value is the correctly
  // rounded float (as strtof gives Nori), not a double rounded a second time.
  std::string_view s = StripPlus(token);
  float value = 0;
  const char* end = s.data() + s.size();
  auto [ptr, ec] = s.empty() ? std::from_chars_result{end, std::errc::invalid_argument}
                             : std::from_chars(s.data(), end, value);
  if (ptr != end || ec == std::errc::invalid_argument) {
    error->message = Quoted(token) + " is not a number";
    return false;
  }
  if (ec == std::errc::result_out_of_range) {
    double d = 0;
    ParseDouble(token, &d);
    if (std::fabs(d) > std::numeric_limits<float>::max()) {
      error->message = Quoted(token) + " is too large for a float";
      return false;
    }
    value = static_cast<float>(d);  // Underflow: 0 or a denormal.
  }
  if (!std::isfinite(value)) {
    error->message = Quoted(token) + " is not a finite number";
    return false;
  }
  *out = value;
  return true;
}

bool ParseFloatValue(std::string_view text, float* out, ValueError* error) {
  std::vector<ValueToken> tokens = SplitValueList(text);
  if (tokens.size() != 1) {
    *error = {tokens.empty() ? std::string("expected a number, found an empty value")
                             : "expected one number, found " + std::to_string(tokens.size()),
              0};
    return false;
  }
  if (!ParseFloatToken(tokens[0].text, out, error)) {
    error->offset = tokens[0].offset;
    return false;
  }
  return true;
}

bool ParseIntegerValue(std::string_view text, int* out, ValueError* error) {
  *error = {};
  std::string_view trimmed = TrimWhitespace(text);
  size_t offset = trimmed.empty() ? 0 : static_cast<size_t>(trimmed.data() - text.data());
  if (trimmed.empty()) {
    *error = {"expected an integer, found an empty value", 0};
    return false;
  }
  constexpr double kMin = std::numeric_limits<int>::min();
  constexpr double kMax = std::numeric_limits<int>::max();
  std::string_view s = StripPlus(trimmed);
  const char* end = s.data() + s.size();
  int value = 0;
  auto [ptr, ec] = std::from_chars(s.data(), end, value);
  if (ptr == end && ec == std::errc()) {
    *out = value;
    return true;
  }
  // Not plain digits (or too many of them): fall back to reading a number and checking it is
  // whole, which accepts "3.0" and "1e3" and explains what is wrong with "3.5".
  double d = 0;
  if (!ParseDouble(trimmed, &d) || std::isnan(d)) {
    *error = {Quoted(trimmed) + " is not an integer", offset};
    return false;
  }
  if (!(d >= kMin && d <= kMax)) {
    *error = {Quoted(trimmed) + " is outside the integer range [" +
                  std::to_string(std::numeric_limits<int>::min()) + ", " +
                  std::to_string(std::numeric_limits<int>::max()) + "]",
              offset};
    return false;
  }
  if (d != std::floor(d)) {
    *error = {Quoted(trimmed) + " is not a whole number", offset};
    return false;
  }
  *out = static_cast<int>(d);
  return true;
}

bool ParseBooleanValue(std::string_view text, bool* out, ValueError* error) {
  *error = {};
  std::string_view trimmed = TrimWhitespace(text);
  std::string lower(trimmed);
  for (char& c : lower)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  if (lower == "true" || lower == "false") {
    *out = lower == "true";
    return true;
  }
  error->message = "expected true or false, found " + Quoted(trimmed);
  return false;
}

bool ParseFloatList(std::string_view text, std::span<float> out, ValueError* error) {
  *error = {};
  std::vector<ValueToken> tokens = SplitValueList(text);
  if (tokens.size() != out.size()) {
    error->message = "expected " + std::to_string(out.size()) + " numbers, found " +
                     std::to_string(tokens.size());
    return false;
  }
  for (size_t i = 0; i < tokens.size(); ++i) {
    if (!ParseFloatToken(tokens[i].text, &out[i], error)) {
      error->offset = tokens[i].offset;
      return false;
    }
  }
  return true;
}

bool ParseVec3Value(std::string_view text, Vec3* out, ValueError* error) {
  float v[3];
  if (!ParseFloatList(text, v, error)) return false;
  *out = Vec3(v[0], v[1], v[2]);
  return true;
}

}  // namespace lanes
