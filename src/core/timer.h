#pragma once
// Wall-clock timing for the statistics the command line prints.

#include <chrono>

namespace lanes {

/// Measures elapsed wall time from construction (or the last Reset).
class Timer {
 public:
  Timer() : start_(Clock::now()) {}
  void Reset() { start_ = Clock::now(); }
  double Milliseconds() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

}  // namespace lanes
