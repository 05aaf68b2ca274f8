#pragma once
// User-facing errors. Bad input is reported as an Error carrying where it was found;
// the command line prints it and exits non-zero. Internal invariants use LANES_CHECK.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>

namespace lanes {

/// Where in an input file something was found. line/column are 1-based; 0 means unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;

  /// "file:line:column", or shorter when line or column are unknown.
  std::string ToString() const {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    if (line > 0 && column > 0) s += ":" + std::to_string(column);
    return s;
  }
};

/// An error in the user's input (scene, mesh, command line). what() is the full message.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  Error(const SourceLocation& where, const std::string& message)
      : std::runtime_error(where.ToString() + ": " + message) {}
};

/// Inside a catch block: the message of the exception in flight, as lanes reports it ("out of
/// memory" for std::bad_alloc, whose what() says nothing a user can act on).
inline std::string CurrentErrorMessage() {
  try {
    throw;
  } catch (const std::bad_alloc&) {
    return "out of memory";
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown error";
  }
}

}  // namespace lanes

/// Always-on check of an internal invariant: a failure is a bug in lanes, not bad input.
#define LANES_CHECK(cond)                                                              \
  do {                                                                                 \
    if (!(cond)) {                                                                     \
      std::fprintf(stderr, "lanes: internal error: %s failed at %s:%d\n", #cond, __FILE__, \
                   __LINE__);                                                          \
      std::abort();                                                                    \
    }                                                                                  \
  } while (0)
