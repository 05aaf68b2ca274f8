#pragma once
// The median-of-passes timer of the benchmarks, `lanes trace` and `lanes bench-simd`.

#include <cstddef>
#include <functional>

#include "accel/accel.h"
#include "harness/trace_work.h"

namespace lanes {

/// Passes are repeated until both bounds are reached.
struct TimingOptions {
  double min_seconds = 0.3;
  int min_passes = 3;
};

/// The median pass, which a stray slow pass (page faults, another process) cannot move.
struct TraceTiming {
  int passes = 0;
  double median_s = 0, min_s = 0, max_s = 0, total_s = 0;
  double mrays_per_s = 0;  ///< rays / median_s / 1e6
};
/// Times `pass` (which traces `rays` rays).
TraceTiming TimePasses(const std::function<void()>& pass, size_t rays, const TimingOptions& options);
/// Times TracePass; `results` holds the last pass's answers.
TraceTiming TimeTrace(const Accel& accel, const TraceWork& work, TraceKernel kernel,
                      TraceResults* results, const TimingOptions& options);

}  // namespace lanes
