#include "app/render_team.h"

#include <algorithm>
#include <cstdio>

#include "app/json_writer.h"
#include "app/mpi_launch.h"
#include "core/error.h"
#include "render/assembly/scene.h"

#if LANES_HAVE_MPI
#include "distributed/distributed_render.h"
#include "distributed/mpi_world.h"
#include "distributed/rank_agreement.h"
#endif

namespace lanes {

#if LANES_HAVE_MPI
struct RenderTeam::Mpi {
  MpiWorld world;
  DistributedRender last;  // the last render's outcome, for the statistics
  TileDispatch dispatch = TileDispatch::kRankZero;  // and how its tiles were handed out
};
#else
struct RenderTeam::Mpi {};
#endif

namespace {

#if LANES_HAVE_MPI
/// The slowest rank's busy time over the mean: 1 when the work was shared evenly.
double LoadBalance(const std::vector<RankFigures>& ranks) {
  double sum = 0, max = 0;
  for (const RankFigures& f : ranks) sum += f.busy_ms, max = std::max(max, f.busy_ms);
  return sum > 0 ? max / (sum / double(ranks.size())) : 1.0;
}
#endif

}  // namespace

RenderTeam::RenderTeam() {
  if (!LaunchedByMpi()) return;
#if LANES_HAVE_MPI
  mpi_ = std::make_unique<Mpi>();
#else
  throw Error("started by an MPI launcher, but this lanes was built without MPI (install libopenmpi-dev and "
              "rebuild); rendering once per rank would write the same files from every rank");
#endif
}

RenderTeam::~RenderTeam() = default;

bool RenderTeam::distributed() const { return mpi_ != nullptr; }

#if LANES_HAVE_MPI

bool RenderTeam::is_root() const { return !mpi_ || mpi_->world.rank() == 0; }

const RankGroup& RenderTeam::ranks() const {
  if (mpi_) return mpi_->world;
  return lone_;
}

void RenderTeam::Load(const std::function<void()>& load, const std::function<uint64_t()>& input_hash) {
  if (!mpi_) return load();
  std::string error;
  try {
    load();
  } catch (...) {
    error = CurrentErrorMessage();
  }
  const std::string disagreement = RankDisagreement(mpi_->world, error, error.empty() ? input_hash() : 0);
  if (disagreement.empty()) return;
  if (is_root()) throw Error(disagreement);
  throw QuietExit{1};
}

void RenderTeam::Build(Scene& scene) {
  if (!mpi_) return scene.BuildAccel(lone_);
  try {
    scene.BuildAccel(mpi_->world);
  } catch (...) {
    std::fprintf(stderr, "lanes: error: rank %d of %d, building the scene: %s\n", mpi_->world.rank(),
                 mpi_->world.size(), CurrentErrorMessage().c_str());
    mpi_->world.Abort(1);
  }
}

RenderResult RenderTeam::Render(const Scene& scene, const RenderOptions& options, int threads,
                                TileDispatch dispatch) {
  if (!mpi_) return lanes::Render(scene, options);
  mpi_->dispatch = dispatch;
  mpi_->last = RenderOnRanks(scene, options, mpi_->world, threads, dispatch);
  DistributedRender& last = mpi_->last;
  if (last.end == DistributedRender::End::kFailed) {
    // Rank 0 reports; EndTogether then ends the job, with MPI_Abort if a rank went silent.
    if (!is_root()) throw QuietExit{1};
    throw Error(last.message);
  }
  if (!is_root()) throw QuietExit{last.end == DistributedRender::End::kInterrupted ? 130 : 0};
  return std::move(last.result);
}

void RenderTeam::AddStats(JsonObject* json) const {
  if (!mpi_) return;
  const std::vector<RankFigures>& ranks = mpi_->last.ranks;
  json->Add("ranks", mpi_->world.size());
  json->Add("tile_dispatch", TileDispatchName(mpi_->dispatch));
  std::vector<JsonObject> per_rank;
  for (const RankFigures& f : ranks) {
    JsonObject o;
    o.Add("rank", f.rank);
    o.Add("threads", f.threads);
    o.Add("tiles", f.tiles);
    o.Add("rays", f.rays);
    o.Add("busy_ms", f.busy_ms);
    o.Add("finish_ms", f.finish_ms);
    per_rank.push_back(o);
  }
  json->Add("per_rank", per_rank);
  json->Add("load_balance", LoadBalance(ranks));
  json->Add("gathered_tiles", mpi_->last.gathered_tiles);
  json->Add("gathered_bytes", mpi_->last.gathered_bytes);
  json->Add("gather_ms", mpi_->last.gather_ms);
}

std::string RenderTeam::Summary() const {
  if (!mpi_) return "";
  char text[96];
  std::snprintf(text, sizeof text, "%d ranks, load balance %.3f (max over mean busy time)", mpi_->world.size(),
                LoadBalance(mpi_->last.ranks));
  return text;
}

std::string RenderTeam::StopNote() const { return mpi_ ? mpi_->last.message : ""; }

int RenderTeam::EndTogether(int status) {
  if (!mpi_) return status;
  if (is_root() && !mpi_->last.all_reported) mpi_->world.Abort(status);
  MPI_Barrier(mpi_->world.comm());
  return status;
}

#else

bool RenderTeam::is_root() const { return true; }
const RankGroup& RenderTeam::ranks() const { return lone_; }
void RenderTeam::Load(const std::function<void()>& load, const std::function<uint64_t()>&) { load(); }
void RenderTeam::Build(Scene& scene) { scene.BuildAccel(lone_); }
RenderResult RenderTeam::Render(const Scene& scene, const RenderOptions& options, int, TileDispatch) {
  return lanes::Render(scene, options);
}
void RenderTeam::AddStats(JsonObject*) const {}
std::string RenderTeam::Summary() const { return ""; }
std::string RenderTeam::StopNote() const { return ""; }
int RenderTeam::EndTogether(int status) { return status; }

#endif

}  // namespace lanes
