#pragma once
// Render progress on stderr: a redrawn bar with ETA on a terminal, plain lines otherwise.

#include <string>

#include "core/timer.h"

namespace lanes {

class ProgressBar {
 public:
  /// enabled = false prints nothing (--quiet).
  ProgressBar(std::string label, bool enabled);
  /// fraction in [0, 1]; cheap to call often (it redraws at most ~10 times a second).
  void Update(double fraction);
  /// Ends the bar's line.
  void Finish();

 private:
  std::string label_;
  bool enabled_, terminal_;
  Timer timer_;
  double last_draw_ms_ = -1e9;
  int last_decile_ = -1;
  bool finished_ = false;
};

}  // namespace lanes
