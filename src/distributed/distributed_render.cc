#include "distributed/distributed_render.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <functional>
#include <memory>
#include <thread>

#include "core/timer.h"
#include "distributed/message_tags.h"
#include "distributed/render_threads.h"
#include "distributed/tile_mailbox.h"
#include "distributed/tile_message.h"
#include "distributed/tile_source.h"
#include "render/frame_render.h"

namespace lanes {
namespace {

// How long rank 0 waits for the others to report after an interrupt: mpirun sends SIGKILL a
// second after the SIGTERM it forwards (Open MPI's odls_base_sigkill_timeout), and the partial
// image must be written before that.
constexpr double kInterruptGraceMs = 300;
// After a failure nothing needs writing, so the others get longer to stop cleanly.
constexpr double kFailureGraceMs = 5000;
// The MPI thread's nap when nothing happened. It starts short, so that a rank whose tiles take
// a millisecond is never left without one, and doubles while nothing happens, so that a long
// render's polling costs its render threads nothing.
class IdleNap {
 public:
  void Reset() { nap_ = kShortest; }
  void Take() {
    std::this_thread::sleep_for(nap_);
    nap_ = std::min(nap_ * 2, kLongest);
  }

 private:
  static constexpr std::chrono::microseconds kShortest{25}, kLongest{800};
  std::chrono::microseconds nap_ = kShortest;
};

void SendBytes(const MpiWorld& world, const void* data, size_t size, int tag) {
  MPI_Send(data, int(size), MPI_BYTE, 0, tag, world.comm());
}

/// Receives the probed message, giving up when `give_up()` says so: a rank killed halfway
/// through sending a tile would otherwise hold rank 0 in MPI_Recv for ever, and with it the
/// partial image. False when it gave up; the request is then left to MPI_Abort.
bool ReceiveBytes(const MpiWorld& world, const MPI_Status& probed, const std::function<bool()>& give_up,
                  std::vector<std::byte>* bytes) {
  int count = 0;
  MPI_Get_count(&probed, MPI_BYTE, &count);
  bytes->resize(size_t(std::max(count, 0)));  // one buffer for every message: no fresh pages per tile
  MPI_Request request;
  MPI_Irecv(bytes->data(), count, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, world.comm(), &request);
  // A tile arrives in microseconds once matched: spin on it at first (a yield would hand the
  // core to a render thread for a whole time slice), then nap so that a slow sender costs the
  // render threads nothing.
  for (int done = 0, polls = 0;; ++polls) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return true;
    if (give_up()) return false;
    if (polls >= 2000) std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

/// Tiles a rank keeps asked for or in hand: one per thread and two more, so a thread never
/// waits for the round trip to rank 0 (nor for a napping MPI thread), yet the frame's last
/// tiles still go to whoever is free. The same for either tile source, so that they differ
/// only in how a tile is handed out.
int TilesToHold(int threads) { return threads + 2; }

/// The options a rank renders its tiles with: `given`, stopped by the rank's own `cancel` flag
/// (set on its interrupt, or when the job stops), with progress shown by rank 0's loop alone.
RenderOptions RankOptions(const RenderOptions& given, const std::atomic<bool>* cancel) {
  RenderOptions options = given;
  options.cancel = cancel;
  options.progress = nullptr;
  return options;
}

bool Interrupted(const RenderOptions& options) {
  return options.cancel && options.cancel->load(std::memory_order_relaxed);
}

/// Every rank but 0: ask for tiles, render them, send them, report.
DistributedRender RenderAsWorker(const Scene& scene, const RenderOptions& given, const MpiWorld& world,
                                 int threads, TileDispatch dispatch) {
  std::atomic<bool> stop{false};
  const RenderOptions options = RankOptions(given, &stop);
  Timer clock;
  FrameRender frame(scene, options);
  const std::unique_ptr<TileSource> tiles = MakeTileSource(dispatch, world, frame.tile_count());
  TileMailbox mailbox;
  RenderThreads pool(frame, mailbox, threads, /*merge_here=*/false, clock);
  DistributedRender out;
  IdleNap nap;
  bool told_interrupt = false, told_failure = false, aborted = false;
  while (true) {
    bool busy = false;
    if (Interrupted(given) && !told_interrupt) {
      stop = true, told_interrupt = true, busy = true;
      tiles->Stop(/*abort=*/false);
      MPI_Send(nullptr, 0, MPI_BYTE, 0, kInterruptedTag, world.comm());
    }
    const std::string failure = mailbox.failure();
    if (!failure.empty() && !told_failure) {
      stop = true, told_failure = true, busy = true;
      tiles->Stop(/*abort=*/false);
      SendBytes(world, failure.data(), failure.size(), kFailureTag);
    }
    if (tiles->Refill(mailbox, TilesToHold(threads))) busy = true;
    if (tiles->Aborted() && !aborted) stop = true, aborted = true;
    for (const std::vector<std::byte>& bytes : mailbox.TakeOutgoing()) {
      SendBytes(world, bytes.data(), bytes.size(), kTileTag);
      busy = true;
    }
    if (tiles->Ended() && mailbox.idle()) break;
    if (busy) nap.Reset();
    else nap.Take();
  }
  mailbox.Close();
  pool.Join();
  for (const std::vector<std::byte>& bytes : mailbox.TakeOutgoing()) SendBytes(world, bytes.data(), bytes.size(), kTileTag);
  RankFigures mine = pool.Sum(world.rank());
  mine.interrupted = told_interrupt ? 1 : 0;
  MPI_Send(&mine, int(sizeof mine), MPI_BYTE, 0, kDoneTag, world.comm());
  tiles->Finish(/*everyone_reported=*/true);
  out.end = (told_failure || aborted) ? DistributedRender::End::kFailed
            : told_interrupt            ? DistributedRender::End::kInterrupted
                                        : DistributedRender::End::kComplete;
  out.message = mailbox.failure();
  out.result.rays = mine.rays;
  return out;
}

/// Rank 0: hand out tiles, render its own share, merge everything, collect the figures.
DistributedRender RenderAsRoot(const Scene& scene, const RenderOptions& given, const MpiWorld& world, int threads,
                               TileDispatch dispatch) {
  enum class Stop { kNo, kInterrupt, kFailure };
  std::atomic<bool> cancel{false};
  const RenderOptions options = RankOptions(given, &cancel);
  Timer clock;
  FrameRender frame(scene, options);
  const int tile_count = frame.tile_count();
  const std::unique_ptr<TileSource> tiles = MakeTileSource(dispatch, world, tile_count);
  TileMailbox mailbox;
  RenderThreads pool(frame, mailbox, threads, /*merge_here=*/true, clock);
  DistributedRender out;
  std::vector<bool> reported(world.size(), false);
  reported[0] = true;
  const auto silent = [&] { return int(std::count(reported.begin(), reported.end(), false)); };
  Stop stop = Stop::kNo;
  double deadline = 0;
  auto stop_now = [&](Stop why, const std::string& message) {
    if (stop == Stop::kFailure || (stop == Stop::kInterrupt && why == Stop::kInterrupt)) return;
    stop = why;
    cancel = true;
    tiles->Stop(/*abort=*/why == Stop::kFailure);
    deadline = clock.Milliseconds() + (why == Stop::kFailure ? kFailureGraceMs : kInterruptGraceMs);
    if (!message.empty()) out.message = message;
  };
  double last_progress = -1;
  IdleNap nap;
  std::vector<std::byte> bytes;  // every message's, reused
  // A message is waited for in full unless the job is stopping and its deadline has passed.
  const std::function<bool()> give_up = [&] {
    if (Interrupted(given)) stop_now(Stop::kInterrupt, "");
    return stop != Stop::kNo && clock.Milliseconds() > deadline;
  };
  while (true) {
    bool busy = false;
    if (Interrupted(given)) stop_now(Stop::kInterrupt, "");
    const std::string failure = mailbox.failure();
    if (!failure.empty()) stop_now(Stop::kFailure, "rank 0: " + failure);
    if (tiles->Refill(mailbox, TilesToHold(threads))) busy = true;
    for (int flag = 1;;) {
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, world.comm(), &flag, &status);
      if (!flag) break;
      busy = true;
      const int from = status.MPI_SOURCE;
      const double receive_start = clock.Milliseconds();
      if (!ReceiveBytes(world, status, give_up, &bytes)) break;
      if (status.MPI_TAG == kTileTag) {
        out.gather_ms += clock.Milliseconds() - receive_start;
        out.gathered_bytes += bytes.size();
        ++out.gathered_tiles;
      }
      switch (status.MPI_TAG) {
        case kRequestTag:
          tiles->Answer(from);
          break;
        case kTileTag: {
          int index = -1;
          try {
            RenderedTile tile = UnpackTile(bytes, frame, &index);
            frame.Merge(index, std::move(tile));
          } catch (const std::exception& e) {
            stop_now(Stop::kFailure, "rank " + std::to_string(from) + ": " + e.what());
          }
          break;
        }
        case kInterruptedTag:
          stop_now(Stop::kInterrupt, "");
          break;
        case kFailureTag:
          stop_now(Stop::kFailure, "rank " + std::to_string(from) + ": " +
                                       std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
          break;
        case kDoneTag:
          if (!reported[from] && bytes.size() == sizeof(RankFigures)) {
            RankFigures figures;
            std::memcpy(&figures, bytes.data(), sizeof figures);
            out.ranks.push_back(figures);
            reported[from] = true;
          }
          break;
        default:
          break;
      }
    }
    const double fraction = double(frame.merged_tiles()) / std::max(tile_count, 1);
    if (given.progress && stop == Stop::kNo && fraction != last_progress) {
      given.progress(fraction);
      last_progress = fraction;
    }
    if (tiles->Ended() && silent() == 0 && mailbox.idle()) break;
    if (stop != Stop::kNo && clock.Milliseconds() > deadline && mailbox.idle()) break;
    if (busy) nap.Reset();
    else nap.Take();
  }
  mailbox.Close();
  pool.Join();
  tiles->Finish(/*everyone_reported=*/silent() == 0);
  RankFigures mine = pool.Sum(0);
  mine.interrupted = Interrupted(given) ? 1 : 0;
  out.ranks.insert(out.ranks.begin(), mine);
  std::sort(out.ranks.begin(), out.ranks.end(), [](const RankFigures& a, const RankFigures& b) { return a.rank < b.rank; });
  out.all_reported = silent() == 0;
  if (!out.all_reported) {
    std::string list;
    for (int r = 1; r < world.size(); ++r)
      if (!reported[r]) list += (list.empty() ? "" : ", ") + std::to_string(r);
    const std::string note = "rank" + std::string(silent() > 1 ? "s " : " ") + list +
                             " did not report back (failed, killed, or still busy)";
    out.message = out.message.empty() ? note : out.message + "; " + note;
  }
  out.end = stop == Stop::kFailure ? DistributedRender::End::kFailed
            : stop == Stop::kInterrupt ? DistributedRender::End::kInterrupted
                                       : DistributedRender::End::kComplete;
  out.result = frame.Resolve(out.end != DistributedRender::End::kComplete, clock.Milliseconds());
  return out;
}

}  // namespace

DistributedRender RenderOnRanks(const Scene& scene, const RenderOptions& options, const MpiWorld& world,
                                int threads, TileDispatch dispatch) {
  threads = std::max(threads, 1);
  return world.rank() == 0 ? RenderAsRoot(scene, options, world, threads, dispatch)
                           : RenderAsWorker(scene, options, world, threads, dispatch);
}

}  // namespace lanes
