#include "harness/bench_timer.h"

#include <algorithm>
#include <chrono>
#include <vector>

namespace lanes {

TraceTiming TimePasses(const std::function<void()>& pass, size_t rays, const TimingOptions& options) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> seconds;
  double total = 0;
  while (int(seconds.size()) < std::max(1, options.min_passes) || total < options.min_seconds) {
    const auto start = Clock::now();
    pass();
    seconds.push_back(std::chrono::duration<double>(Clock::now() - start).count());
    total += seconds.back();
  }
  std::sort(seconds.begin(), seconds.end());
  const size_t m = seconds.size();
  TraceTiming timing;
  timing.passes = int(m);
  timing.median_s = m % 2 ? seconds[m / 2] : 0.5 * (seconds[m / 2 - 1] + seconds[m / 2]);
  timing.min_s = seconds.front();
  timing.max_s = seconds.back();
  timing.total_s = total;
  timing.mrays_per_s = timing.median_s > 0 ? double(rays) / timing.median_s * 1e-6 : 0.0;
  return timing;
}

TraceTiming TimeTrace(const Accel& accel, const TraceWork& work, TraceKernel kernel,
                      TraceResults* results, const TimingOptions& options) {
  return TimePasses([&] { TracePass(accel, work, kernel, results); }, work.rays, options);
}

}  // namespace lanes
