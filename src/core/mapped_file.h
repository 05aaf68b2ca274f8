#pragma once
// A whole file mapped read-only into memory. Reading a large mesh this way skips the
// zero-filled buffer and the copy a std::string read costs (page faults dominate both).

#include <cstddef>
#include <string>
#include <string_view>

namespace lanes {

class MappedFile {
 public:
  /// Maps path; throws Error naming the file if it cannot be opened, is not a regular file,
  /// or is larger than max_bytes.
  /// `what` names the kind of file in messages ("mesh file").
  MappedFile(const std::string& path, size_t max_bytes, const char* what = "file");
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::string_view text() const { return {data_, size_}; }

 private:
  const char* data_ = nullptr;
  size_t size_ = 0;
};

}  // namespace lanes
