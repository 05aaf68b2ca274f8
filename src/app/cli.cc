#include "app/cli.h"

#include <signal.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "app/arguments.h"
#include "app/commands.h"
#include "app/json_writer.h"
#include "app/progress_bar.h"
#include "app/render_team.h"
#include "app/stats_report.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/log.h"
#include "core/timer.h"
#include "geometry/mesh_file.h"
#include "io/image_io.h"
#include "render/integrators/integrator.h"
#include "render/renderer.h"
#include "render/assembly/scene_loader.h"
#include "harness/ttest_runner.h"
#include "scene/scene_node.h"
#include "scene/xml_reader.h"
#include "simd/simd_targets.h"

namespace lanes {
namespace {

constexpr const char* kUsage =
    "usage:\n"
    "  lanes render SCENE.xml [-o OUT.exr] [--spp N] [--threads N] [--seed N] [--quiet]\n"
    "                         [--stats-json FILE] [--aov albedo,normal,depth]\n"
    "                         [-D NAME=VALUE]...   (a Mitsuba 3 scene's $NAME parameters)\n"
    "                         [--crop X0,Y0,X1,Y1]   (pixels [X0,X1) x [Y0,Y1): X1, Y1 exclusive)\n"
    "                         [--tile-dispatch rank0|counter]   (under mpirun)\n"
    "  mpirun -np N lanes render SCENE.xml [options as for render]   (one frame across N ranks)\n"
    "  lanes merge OUT.exr PART.exr... [--quiet]   (crops of one render into OUT.exr, OUT.png)\n"
    "  lanes SCENE.xml [--no-gui] [options as for render]   (Nori-style shorthand)\n"
    "  lanes bvh MESH [--threads N] [--bvh-width 2|4|8|16] [--simd TARGET] [--json]\n"
    "  lanes rays MESH --kind primary|shadow|diffuse [--width W] [--height H] [--seed N]\n"
    "                      [--threads N] -o FILE.rays\n"
    "  lanes trace MESH FILE.rays [--kernel single|packet4|packet8|packet16|hybrid|auto]\n"
    "                      [--bvh-width 2|4|8|16] [--simd auto|scalar|sse4|avx2|avx512]\n"
    "                      [--threads N] [--min-time SECONDS] [-o FILE.hits] [--json] [--stats]\n"
    "  lanes bench-simd [MESH] [--threads N] [--out-dir DIR] [--width W] [--height H]\n"
    "                   [--bvh-width 2|4|8|16] [--triangles N] [--min-time SECONDS]\n"
    "      MESH: an .obj, .ply or .serialized file (of a .serialized, its first shape)\n"
    "  lanes warptest WARP [--alpha A] [--kd K] [--theta DEG] [--pdf WARP] [--samples N]\n"
    "                      [--resolution R] [--seed N] [--level L] [--json]\n"
    "      WARP: square, tent, disk, uniform_sphere, uniform_hemisphere, cosine_hemisphere,\n"
    "            beckmann, ggx_vndf, microfacet_brdf (exit 0 when the chi-square test passes)\n"
    "  lanes --help | --version\n";

int RunBvh(const std::vector<std::string>& args) {
  std::string mesh_path;
  int threads = 0;
  int bvh_width = AccelOptions{}.bvh_width;  // the renderer's tree unless asked otherwise
  std::string simd = "auto";
  bool json_out = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--threads") threads = int(ParseIntegerOption(a, TakeArgValue(args, i), 1, 4096));
    else if (a == "--bvh-width") bvh_width = ParseBvhWidthOption(a, TakeArgValue(args, i));
    else if (a == "--simd") simd = TakeArgValue(args, i);
    else if (a == "--json") json_out = true;
    else if (!a.empty() && a[0] == '-') throw UsageError{"unknown option '" + a + "'"};
    else if (mesh_path.empty()) mesh_path = a;
    else throw UsageError{"more than one mesh given"};
  }
  if (mesh_path.empty()) throw UsageError{"no mesh file given"};
  ApplySimdOption("--simd", simd);
  auto thread_limit = LimitThreadCount(threads);
  Timer load_timer;
  MeshSoA mesh = LoadMeshFile(mesh_path);
  const double load_ms = load_timer.Milliseconds();
  const MeshSoA* list[] = {&mesh};
  Accel accel = Accel::Build(list, AccelOptions{bvh_width});
  const BvhStats& s = accel.stats();
  if (json_out) {
    JsonObject json;
    json.Add("mesh", mesh_path);
    json.Add("load_ms", load_ms);
    AddBvhStats(s, &json);
    json.Add("degenerate_dropped", mesh.dropped_degenerate);
    json.Add("threads", ActiveThreadCount());
    std::printf("%s\n", json.ToString().c_str());
  } else {
    std::printf("mesh     %s\n", mesh_path.c_str());
    std::printf("load     %9.1f ms  %s triangles (%s degenerate dropped)\n", load_ms,
                GroupDigits(mesh.TriangleCount()).c_str(), GroupDigits(mesh.dropped_degenerate).c_str());
    std::printf("build    %9.1f ms  %d threads\n", s.build_ms, ActiveThreadCount());
    std::printf("bvh      %s\n", FormatBvhStats(s).c_str());
  }
  return 0;
}

}  // namespace

int RunLanes(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty()) throw UsageError{"no command given"};
    const std::string command = args[0];
    if (command == "--help" || command == "-h" || command == "help") {
      std::printf("%s", kUsage);
      return 0;
    }
    if (command == "--version") {
      std::printf("lanes 0.1\n");
      return 0;
    }
    std::vector<std::string> rest(args.begin() + 1, args.end());
    if (command == "render") return RunRenderCommand(rest);
    if (command == "merge") return RunMergeCommand(rest);
    if (command == "bvh") return RunBvh(rest);
    if (command == "rays") return RunRaysCommand(rest);
    if (command == "trace") return RunTraceCommand(rest);
    if (command == "bench-simd") return RunBenchSimdCommand(rest);
    if (command == "warptest") return RunWarptestCommand(rest);
    // Nori-style `lanes scene.xml [--no-gui]`: any argument list naming an .xml file renders it.
    for (const std::string& a : args)
      if (a.size() > 4 && a.compare(a.size() - 4, 4, ".xml") == 0) return RunRenderCommand(args);
    throw UsageError{"unknown command '" + command + "'"};
  } catch (...) {
    return ReportCurrentError();
  }
}

int ReportCurrentError() {
  try {
    throw;
  } catch (const QuietExit& e) {
    return e.status;  // an MPI rank whose failure rank 0 reports
  } catch (const UsageError& e) {
    std::fprintf(stderr, "lanes: %s\n%s", e.message.c_str(), kUsage);
    return 2;
  } catch (...) {
    std::fprintf(stderr, "lanes: error: %s\n", CurrentErrorMessage().c_str());
    return 1;
  }
}

}  // namespace lanes
