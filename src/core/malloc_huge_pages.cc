#include "core/malloc_huge_pages.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

namespace lanes {
namespace {

constexpr const char* kTunable = "glibc.malloc.hugetlb";

bool SanitizedBuild() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || __has_feature(thread_sanitizer)
  return true;
#else
  return false;
#endif
#else
  return false;
#endif
}

}  // namespace

void ReexecWithHugePageMalloc(char** argv) {
#if defined(__GLIBC__)
  if (SanitizedBuild() || argv == nullptr || argv[0] == nullptr) return;
  const char* current = std::getenv("GLIBC_TUNABLES");
  // Present (set by us or by the user, whatever its value): run as we are.
  if (current != nullptr && std::strstr(current, kTunable) != nullptr) return;
  std::string tunables = current != nullptr && *current != '\0' ? std::string(current) + ":" : std::string();
  tunables += std::string(kTunable) + "=1";
  if (setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // exec failed (no /proc, say): go on with ordinary pages, and do not try again.
#else
  (void)argv;
#endif
}

}  // namespace lanes
