#pragma once
// Output files appear whole or not at all: written to a temporary beside the target, then
// renamed into place.

#include <functional>
#include <ostream>
#include <string>

namespace lanes {

/// The temporary name used for `path` while it is being written (same directory).
std::string TemporaryPathFor(const std::string& path);

/// Calls write() on a stream to a temporary file and renames it to `path` if write() returned
/// true and every write succeeded. Otherwise removes the temporary and throws Error naming
/// `path` and the system's reason.
void WriteFileAtomically(const std::string& path, const std::function<bool(std::ostream&)>& write);

}  // namespace lanes
