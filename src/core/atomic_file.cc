#include "core/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace lanes {

std::string TemporaryPathFor(const std::string& path) { return path + ".tmp-" + std::to_string(::getpid()); }

void WriteFileAtomically(const std::string& path, const std::function<bool(std::ostream&)>& write) {
  const std::string tmp = TemporaryPathFor(path);
  bool ok = false;
  int saved_errno = 0;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    errno = 0;
    if (out) ok = write(out) && bool(out.flush());
    saved_errno = errno;
  }
  std::error_code ec;
  if (ok) std::filesystem::rename(tmp, path, ec);
  if (!ok || ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    const std::string reason = ec ? ec.message() : (saved_errno != 0 ? std::strerror(saved_errno) : "I/O error");
    throw Error(SourceLocation{path}, "cannot write file: " + reason);
  }
}

}  // namespace lanes
