#include "distributed/render_threads.h"

#include <algorithm>

#include "core/error.h"
#include "distributed/tile_message.h"

namespace lanes {

RenderThreads::RenderThreads(FrameRender& frame, TileMailbox& mailbox, int count, bool merge_here, const Timer& clock)
    : figures_(count) {
  for (int t = 0; t < count; ++t)
    threads_.emplace_back([&frame, &mailbox, &clock, merge_here, t, this] { Loop(frame, mailbox, merge_here, clock, figures_[t]); });
}

void RenderThreads::Join() {
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
}

RankFigures RenderThreads::Sum(int rank) const {
  RankFigures f;
  f.rank = rank;
  f.threads = int32_t(figures_.size());
  for (const PerThread& t : figures_) {
    f.tiles += t.tiles;
    f.rays += t.rays;
    f.busy_ms += t.busy_ms / double(figures_.size());
    f.finish_ms = std::max(f.finish_ms, t.finish_ms);
  }
  return f;
}

void RenderThreads::Loop(FrameRender& frame, TileMailbox& mailbox, bool merge_here, const Timer& clock, PerThread& mine) {
  for (int index; (index = mailbox.Take()) >= 0;) {
    try {
      const double start = clock.Milliseconds();
      RenderedTile tile = frame.RenderTile(index);
      const double end = clock.Milliseconds();
      // A tile skipped after a cancel carries nothing worth sending or counting.
      const bool rendered = tile.complete || tile.rays > 0;
      if (rendered) {
        ++mine.tiles;
        mine.rays += tile.rays;
        mine.busy_ms += end - start;
        mine.finish_ms = end;
      }
      if (merge_here) {
        frame.Merge(index, std::move(tile));
        mailbox.Done({});
      } else {
        std::vector<std::byte> bytes = rendered ? PackTile(index, tile) : std::vector<std::byte>{};
        frame.Recycle(std::move(tile));
        mailbox.Done(std::move(bytes));
      }
    } catch (...) {
      mailbox.Fail(CurrentErrorMessage());
      mailbox.Done({});
    }
  }
}

}  // namespace lanes
