// `mpirun -np N lanes render` on loopback, end to end on the real binary: the image is bit for
// bit the single-process one for any rank and thread count (AO with AOVs, the path tracer, the
// photon mapper), and the job ends cleanly on every rank when one rank fails to load, loads
// another scene, is killed, or the job is interrupted; with either tile dispatch (rank 0's
// messages or the shared counter). Skipped in builds without MPI.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "running_process.h"
#include "small_cornell.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::CommandResult;
using testing::RunCommand;
using testing::WriteCornell;
using testing::ReadFile;
using testing::Running;
using testing::RunLanesBinary;
using testing::TempDir;
using testing::WriteFile;

#ifdef LANES_MPIEXEC
constexpr const char* kMpiexec = LANES_MPIEXEC;
#else
constexpr const char* kMpiexec = "";
#endif

#define SKIP_WITHOUT_MPI() \
  if (std::string(kMpiexec).empty()) GTEST_SKIP() << "lanes was built without MPI"

// Tests and CI run as root in containers; Open MPI refuses that unless told twice.
const std::string kAllowRoot = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ";

/// The environment and mpirun line for `ranks` ranks on this machine (more ranks than cores).
std::string Mpirun(int ranks) {
  return kAllowRoot + "'" + kMpiexec + "' -np " + std::to_string(ranks) + " --oversubscribe ";
}

/// Renders `scene` alone and under mpirun for each (ranks, threads), and expects every EXR to
/// be the single-process one byte for byte.
void ExpectSameImageOnRanks(const TempDir& dir, const std::string& scene, const std::string& options) {
  const CommandResult one = RunLanesBinary("render '" + scene + "' -o '" + dir.File("one.exr") + "' --quiet " + options);
  ASSERT_EQ(one.status, 0) << one.output;
  const std::string reference = ReadFile(dir.File("one.exr"));
  ASSERT_FALSE(reference.empty());
  for (const auto& [ranks, threads] : std::vector<std::pair<int, int>>{{2, 1}, {3, 1}, {2, 2}}) {
    const std::string out = dir.File("r" + std::to_string(ranks) + "t" + std::to_string(threads) + ".exr");
    const CommandResult r = RunLanesBinary(
        "render '" + scene + "' -o '" + out + "' --quiet --threads " + std::to_string(threads) + " " + options,
        Mpirun(ranks));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(ReadFile(out) == reference) << ranks << " ranks x " << threads << " threads differ from one process";
  }
}

TEST(MpiRender, AmbientOcclusionWithAovsIsBitIdenticalOnAnyRankCount) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  const std::string scene = WriteCornell(dir.path(), "ao.xml", R"(<integrator type="ao"/>)", 200, 136);
  ExpectSameImageOnRanks(dir, scene, "--spp 4 --seed 5 --aov albedo,normal,depth");
}

TEST(MpiRender, PathTracerIsBitIdenticalOnAnyRankCount) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  const std::string scene = WriteCornell(dir.path(), "path.xml", R"(<integrator type="path_mis"/>)", 200, 136);
  ExpectSameImageOnRanks(dir, scene, "--spp 4");
}

TEST(MpiRender, ACropIsBitIdenticalOnAnyRankCount) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  const std::string scene = WriteCornell(dir.path(), "path.xml", R"(<integrator type="path_mis"/>)", 200, 136);
  ExpectSameImageOnRanks(dir, scene, "--spp 2 --crop 17,9,151,101");
}

TEST(MpiRender, PhotonMapperBuildsTheSameMapOnAnyRankCount) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  // Enough photons for several waves, so the ranks exchange more than one.
  const std::string scene = WriteCornell(
      dir.path(), "pm.xml", R"(<integrator type="photonmapper"><integer name="photonCount" value="150000"/></integrator>)", 128,
      96);
  ExpectSameImageOnRanks(dir, scene, "--spp 2");
}

TEST(MpiRender, TheCounterDispatchIsBitIdenticalOnAnyRankCount) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  const std::string scene = WriteCornell(dir.path(), "path.xml", R"(<integrator type="path_mis"/>)", 200, 136);
  // Alone the option changes nothing, so the reference is the plain single-process image.
  ExpectSameImageOnRanks(dir, scene, "--spp 4 --tile-dispatch counter");
}

TEST(MpiRender, AnUnknownTileDispatchIsAUsageError) {
  TempDir dir;
  const std::string scene = WriteCornell(dir.path(), "ao.xml", R"(<integrator type="ao"/>)", 32, 32);
  const CommandResult r = RunLanesBinary("render '" + scene + "' -o '" + dir.File("out.exr") + "' --tile-dispatch rma");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--tile-dispatch: 'rma' is neither rank0 nor counter"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.File("out.exr")));
}

/// Renders a 7 x 5 tile AO frame on 3 ranks with `dispatch` and checks the statistics: every
/// rank reported, the dispatch is named, and the ranks' tiles add up to the frame (none lost
/// or rendered twice).
void ExpectStatisticsOfEveryRank(const std::string& dispatch) {
  TempDir dir;
  const std::string scene = WriteCornell(dir.path(), "ao.xml", R"(<integrator type="ao"/>)", 200, 136);
  const CommandResult r = RunLanesBinary("render '" + scene + "' -o '" + dir.File("out.exr") +
                                             "' --quiet --spp 2 --tile-dispatch " + dispatch + " --stats-json '" +
                                             dir.File("s.json") + "'",
                                         Mpirun(3));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string json = ReadFile(dir.File("s.json"));
  EXPECT_NE(json.find(R"("ranks": 3)"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("tile_dispatch": ")" + dispatch + R"(")"), std::string::npos) << json;
  for (const char* rank : {R"("rank": 0)", R"("rank": 1)", R"("rank": 2)"})
    EXPECT_NE(json.find(rank), std::string::npos) << json;
  EXPECT_NE(json.find(R"("load_balance": )"), std::string::npos) << json;
  // The tiles of the per-rank figures add up to the frame's 7 x 5.
  int tiles = 0;
  for (size_t at = 0; (at = json.find(R"("tiles": )", at)) != std::string::npos; at += 9) tiles += std::stoi(json.substr(at + 9));
  EXPECT_EQ(tiles, 35) << json;
}

TEST(MpiRender, StatisticsReportEveryRank) {
  SKIP_WITHOUT_MPI();
  ExpectStatisticsOfEveryRank("rank0");
}

TEST(MpiRender, StatisticsReportEveryRankWithTheCounterDispatch) {
  SKIP_WITHOUT_MPI();
  ExpectStatisticsOfEveryRank("counter");
}

TEST(MpiRender, ABadSceneOnOneRankEndsTheJobWithRankZerosMessage) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  const std::string good = WriteCornell(dir.path(), "good.xml", R"(<integrator type="ao"/>)", 64, 64);
  std::string xml = ReadFile(good);
  xml.replace(xml.find(R"(value="64"/>)"), 12, R"(value="-3"/>)");  // the sampler's sampleCount
  WriteFile(dir.File("bad.xml"), xml);
  // Rank 1 reads another file, as a node with a broken copy of the scene would.
  const std::string lanes = std::string("'") + LANES_BINARY + "'";
  const CommandResult r = RunCommand(Mpirun(2) + "sh -c 'if [ \"$OMPI_COMM_WORLD_RANK\" = 1 ]; then s=bad; else s=good; fi; exec " +
                                   lanes + " render " + dir.path().string() + "/$s.xml -o " + dir.File("out.exr") + " --quiet'");
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("lanes: error: rank 1 of 2 failed to load the scene: " + dir.File("bad.xml") + ":9:"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.File("out.exr")));
  EXPECT_FALSE(std::filesystem::exists(dir.File("out.png")));
}

TEST(MpiRender, ARankWithAnotherCopyOfTheSceneEndsTheJob) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  WriteCornell(dir.path(), "s.xml", R"(<integrator type="ao"/>)", 64, 64);
  // Rank 2's copy of the scene, where a mesh differs by a comment: the same image, but not the
  // same scene files.
  const std::filesystem::path other = dir.path() / "node2";
  std::filesystem::create_directory(other);
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    if (e.is_regular_file()) std::filesystem::copy_file(e.path(), other / e.path().filename());
  WriteFile((other / "floor.obj").string(), ReadFile((other / "floor.obj").string()) + "# edited on one node\n");
  const std::string lanes = std::string("'") + LANES_BINARY + "'";
  const CommandResult r = RunCommand(Mpirun(3) + "sh -c 'if [ \"$OMPI_COMM_WORLD_RANK\" = 2 ]; then d=" +
                                    other.string() + "; else d=" + dir.path().string() + "; fi; exec " + lanes +
                                   " render $d/s.xml -o " + dir.File("out.exr") + " --quiet'");
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("lanes: error: the ranks loaded different scenes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ranks 0, 1: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rank 2: "), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.File("out.exr")));
}

/// An AO render of the Cornell box long enough (hundreds of tiles at 256 spp) to be stopped.
std::string WriteSlowScene(const TempDir& dir) {
  return WriteCornell(dir.path(), "slow.xml", R"(<integrator type="ao"/>)", 640, 480);
}

/// Interrupts a 2-rank render with `dispatch` at 10% and expects the partial image from rank 0.
void ExpectInterruptWritesThePartialImage(const std::string& dispatch) {
  TempDir dir;
  const std::string scene = WriteSlowScene(dir);
  const std::string out = dir.File("out.exr");
  Running job({"OMPI_ALLOW_RUN_AS_ROOT=1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1", kMpiexec, "-np", "2", "--oversubscribe",
               LANES_BINARY, "render", scene, "-o", out, "--spp", "256", "--tile-dispatch", dispatch},
              "env");
  ASSERT_TRUE(job.started());
  ASSERT_TRUE(job.WaitFor("rendering: 10%", 60)) << job.output();
  job.Signal(SIGINT);  // what Ctrl-C in mpirun's terminal does; mpirun sends SIGTERM to every rank
  EXPECT_NE(job.Wait(), 0) << job.output();
  EXPECT_NE(job.output().find("partial image written to " + dir.File("out.partial.exr")), std::string::npos)
      << job.output();
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir.File("out.png")));
  EXPECT_TRUE(std::filesystem::exists(dir.File("out.partial.exr")));
  EXPECT_TRUE(std::filesystem::exists(dir.File("out.partial.png")));
}

TEST(MpiRender, InterruptingTheJobWritesThePartialImageFromRankZero) {
  SKIP_WITHOUT_MPI();
  ExpectInterruptWritesThePartialImage("rank0");
}

TEST(MpiRender, InterruptingACounterDispatchedJobWritesThePartialImage) {
  SKIP_WITHOUT_MPI();
  ExpectInterruptWritesThePartialImage("counter");
}

/// Kills rank 1 of a 2-rank render with `dispatch` a second in; rank 0 must end the job (with
/// the counter, without waiting in the window's collective free for a rank that is gone).
void ExpectAKilledRankEndsTheJob(const std::string& dispatch) {
  TempDir dir;
  const std::string scene = WriteSlowScene(dir);
  const std::string out = dir.File("out.exr");
  // Rank 1 renders in the background of its shell and is killed with SIGKILL a second in.
  const std::string lanes = std::string("'") + LANES_BINARY + "' render " + scene + " -o " + out +
                            " --spp 256 --quiet --tile-dispatch " + dispatch;
  const std::string script = "if [ \"$OMPI_COMM_WORLD_RANK\" = 1 ]; then " + lanes +
                             " & p=$!; sleep 1; kill -9 $p; wait $p; exit 137; else exec " + lanes + "; fi";
  const CommandResult r = RunCommand(Mpirun(2) + "sh -c '" + script + "'");
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("rank 1 did not report back"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir.File("out.png")));
}

TEST(MpiRender, AKilledRankEndsTheJobWithoutAFinalImage) {
  SKIP_WITHOUT_MPI();
  ExpectAKilledRankEndsTheJob("rank0");
}

TEST(MpiRender, AKilledRankEndsACounterDispatchedJob) {
  SKIP_WITHOUT_MPI();
  ExpectAKilledRankEndsTheJob("counter");
}

}  // namespace
}  // namespace lanes
