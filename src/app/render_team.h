#pragma once
// Who renders a `lanes render`: this process alone, or every rank of the MPI job mpirun
// started it in. The render command runs the same steps either way; the team decides what a
// step means across ranks (which rank prints and writes, how a failure on one rank ends all).

#include <functional>
#include <memory>
#include <string>

#include "core/rank_group.h"
#include "distributed/tile_dispatch.h"
#include "render/renderer.h"

namespace lanes {

class JsonObject;
struct Scene;

/// Thrown on a rank that must end quietly with this exit status (rank 0 reports for it).
struct QuietExit {
  int status;
};

class RenderTeam {
 public:
  /// Joins the MPI job when launched by an MPI launcher; throws Error when this build of lanes
  /// has no MPI (each rank would otherwise render the whole frame and write the same files).
  RenderTeam();
  ~RenderTeam();
  RenderTeam(const RenderTeam&) = delete;
  RenderTeam& operator=(const RenderTeam&) = delete;

  bool distributed() const;
  /// The rank that prints, writes the outputs and reports for everyone (the only one alone).
  bool is_root() const;
  const RankGroup& ranks() const;

  /// Runs `load` on every rank, then checks that every rank loaded the same scene
  /// (`input_hash` of what it loaded). Alone, `load`'s errors pass through. Across ranks,
  /// rank 0 throws one Error naming each failing rank and its error (or the ranks whose
  /// scene differs), and the other ranks throw QuietExit{1}.
  void Load(const std::function<void()>& load, const std::function<uint64_t()>& input_hash);
  /// Scene::BuildAccel across the team. A failure on one rank under MPI ends the job at once
  /// (the others may be inside the photon map's collective), with that rank's message.
  void Build(Scene& scene);
  /// Renders the frame. On rank 0 the result is the image (a partial one when cancelled);
  /// after a failure on any rank, rank 0 throws Error with the failing rank's message and the
  /// others throw QuietExit{1}. On other ranks the result holds only counts. `dispatch` says
  /// how the ranks share out the tiles (the same on every rank); alone it changes nothing.
  RenderResult Render(const Scene& scene, const RenderOptions& options, int threads,
                      TileDispatch dispatch = TileDispatch::kRankZero);
  /// Under MPI: rank count, the tile dispatch, per-rank tiles, rays and busy time, and the
  /// load balance.
  void AddStats(JsonObject* json) const;
  /// Under MPI: "N ranks, load balance B"; empty alone.
  std::string Summary() const;
  /// Why the render stopped early beyond this process (ranks that did not report), or empty.
  std::string StopNote() const;
  /// Under MPI, where every rank's command ends: waits until every rank got here (so none
  /// exits before rank 0 has written and reported), then returns `status`. When a rank never
  /// reported back from the render, rank 0 ends the job here instead (MPI_Abort with `status`):
  /// the silent rank might never arrive.
  int EndTogether(int status);

 private:
  struct Mpi;
  std::unique_ptr<Mpi> mpi_;
  LoneProcess lone_;
};

}  // namespace lanes
