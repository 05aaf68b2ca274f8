#include "app/progress_bar.h"

#include <unistd.h>

#include <cstdio>

namespace lanes {

ProgressBar::ProgressBar(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled), terminal_(::isatty(STDERR_FILENO) == 1) {}

void ProgressBar::Update(double fraction) {
  if (!enabled_ || finished_) return;
  const double ms = timer_.Milliseconds();
  if (terminal_) {
    if (ms - last_draw_ms_ < 100 && fraction < 1.0) return;
    last_draw_ms_ = ms;
    constexpr int kWidth = 40;
    const int filled = int(fraction * kWidth);
    std::string bar(size_t(filled), '#');
    bar.append(size_t(kWidth - filled), '-');
    const double eta_s = fraction > 0 ? ms * (1.0 - fraction) / fraction / 1000.0 : 0.0;
    std::fprintf(stderr, "\r%s [%s] %3d%%  %.1fs elapsed, ETA %.1fs ", label_.c_str(), bar.c_str(),
                 int(fraction * 100), ms / 1000.0, eta_s);
    std::fflush(stderr);
  } else {
    const int decile = int(fraction * 10);
    if (decile == last_decile_) return;
    last_decile_ = decile;
    std::fprintf(stderr, "%s: %d%% (%.1fs)\n", label_.c_str(), decile * 10, ms / 1000.0);
  }
}

void ProgressBar::Finish() {
  if (!enabled_ || finished_) return;
  Update(1.0);
  finished_ = true;
  if (terminal_) std::fprintf(stderr, "\n");
}

}  // namespace lanes
