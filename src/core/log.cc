#include "core/log.h"

#include <atomic>
#include <cstdio>

namespace lanes {
namespace {
std::atomic<bool> g_enabled{true};
std::atomic<int> g_count{0};
}  // namespace

void Warn(const std::string& message) {
  g_count.fetch_add(1, std::memory_order_relaxed);
  if (g_enabled.load(std::memory_order_relaxed))
    std::fprintf(stderr, "lanes: warning: %s\n", message.c_str());
}

void SetWarningsEnabled(bool enabled) { g_enabled.store(enabled); }
int WarningCount() { return g_count.load(); }

}  // namespace lanes
