#include "core/mapped_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"

namespace lanes {

MappedFile::MappedFile(const std::string& path, size_t max_bytes, const char* what) {
  // O_NONBLOCK: opening a FIFO (say filename="/dev/stdin" or a named pipe) would otherwise
  // wait for a writer forever; fstat then refuses anything that is not a regular file.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw Error(SourceLocation{path}, std::string("cannot open ") + what);
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw Error(SourceLocation{path}, std::string("not a regular file (") + what + ")");
  }
  if (uint64_t(st.st_size) > max_bytes) {
    ::close(fd);
    throw Error(SourceLocation{path}, std::string(what) + " is larger than " + std::to_string(max_bytes >> 20) + " MiB; refusing to load it");
  }
  size_ = size_t(st.st_size);
  if (size_ > 0) {
    // MAP_POPULATE maps the whole file up front: one call instead of a fault per page.
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (p == MAP_FAILED) {
      ::close(fd);
      throw Error(SourceLocation{path}, std::string("cannot read ") + what);
    }
    data_ = static_cast<const char*>(p);
  }
  ::close(fd);
}

MappedFile::~MappedFile() {
  if (data_) ::munmap(const_cast<char*>(data_), size_);
}

}  // namespace lanes
