#include "core/memory_budget.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace lanes {
namespace {

/// "123", "64K", "2G" (powers of 1024); false for anything else.
bool ParseByteCount(const std::string& text, uint64_t* out) {
  size_t i = 0;
  uint64_t value = 0;
  while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
    const uint64_t digit = uint64_t(text[i] - '0');
    if (value > (UINT64_MAX - digit) / 10) return false;
    value = value * 10 + digit;
    ++i;
  }
  if (i == 0) return false;
  int shift = 0;
  if (i < text.size()) {
    switch (std::toupper(static_cast<unsigned char>(text[i]))) {
      case 'K': shift = 10; break;
      case 'M': shift = 20; break;
      case 'G': shift = 30; break;
      case 'T': shift = 40; break;
      default: return false;
    }
    ++i;
    if (i < text.size() && (text[i] == 'B' || text[i] == 'b')) ++i;  // "2GB" reads as 2 GiB
  }
  if (i != text.size() || (shift > 0 && value > (UINT64_MAX >> shift))) return false;
  *out = value << shift;
  return true;
}

/// This process's cgroup v2 memory.max, or UINT64_MAX when there is none or it says "max".
uint64_t CgroupLimit() {
  std::ifstream cgroup("/proc/self/cgroup");
  std::string line, dir;
  while (std::getline(cgroup, line))
    if (line.rfind("0::", 0) == 0) dir = line.substr(3);
  if (dir.empty()) return UINT64_MAX;
  std::ifstream max_file("/sys/fs/cgroup" + dir + "/memory.max");
  std::string text;
  uint64_t bytes = 0;
  if (!(max_file >> text) || !ParseByteCount(text, &bytes)) return UINT64_MAX;
  return bytes;
}

uint64_t RlimitBytes(int resource) {
  struct rlimit limit {};
  if (::getrlimit(resource, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return UINT64_MAX;
  return uint64_t(limit.rlim_cur);
}

/// What the machine and the process limits allow; they do not change while lanes runs.
uint64_t SystemBudget() {
  uint64_t budget = UINT64_MAX;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page_size = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page_size > 0) budget = SaturatingMul(uint64_t(pages), uint64_t(page_size));
  return std::min({budget, RlimitBytes(RLIMIT_AS), RlimitBytes(RLIMIT_DATA), CgroupLimit()});
}

}  // namespace

uint64_t MemoryBudgetBytes() {
  static const uint64_t system_budget = SystemBudget();
  uint64_t budget = system_budget;
  if (const char* env = std::getenv(kMemoryLimitVariable); env && *env) {
    uint64_t limit = 0;
    if (!ParseByteCount(env, &limit))
      throw Error(std::string(kMemoryLimitVariable) + "='" + env +
                  "' is not a byte count (expected e.g. 512M, 2G or 1073741824)");
    budget = std::min(budget, limit);
  }
  return budget;
}

namespace {

/// The refusal message, or empty when `bytes` fits.
std::string Refusal(uint64_t bytes, const std::string& what) {
  const uint64_t budget = MemoryBudgetBytes();
  if (bytes <= budget) return {};
  return what + " needs about " + FormatBytes(bytes) + " of memory, more than the " + FormatBytes(budget) +
         " this machine (or " + kMemoryLimitVariable + ") allows; refusing it before allocating anything";
}

}  // namespace

void CheckFitsInMemory(uint64_t bytes, const std::string& what, const SourceLocation& where) {
  if (std::string message = Refusal(bytes, what); !message.empty()) throw Error(where, message);
}

void CheckFitsInMemory(uint64_t bytes, const std::string& what) {
  if (std::string message = Refusal(bytes, what); !message.empty()) throw Error(message);
}

std::string FormatBytes(uint64_t bytes) {
  if (bytes < 1024) return std::to_string(bytes) + " bytes";
  const char* units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double value = double(bytes) / 1024;
  int unit = 0;
  while (value >= 1024 && unit + 1 < 6) value /= 1024, ++unit;
  char text[32];
  std::snprintf(text, sizeof text, "%.1f %s", value, units[unit]);
  return text;
}

}  // namespace lanes
