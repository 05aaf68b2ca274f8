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
#include "app/stats_report.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/log.h"
#include "core/timer.h"
#include "geometry/obj_loader.h"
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
    "  lanes SCENE.xml [--no-gui] [options as for render]   (Nori-style shorthand)\n"
    "  lanes bvh MESH.obj [--threads N] [--bvh-width 2|4|8|16] [--simd TARGET] [--json]\n"
    "  lanes rays MESH.obj --kind primary|shadow|diffuse [--width W] [--height H] [--seed N]\n"
    "                      [--threads N] -o FILE.rays\n"
    "  lanes trace MESH.obj FILE.rays [--kernel single|packet4|packet8|packet16|hybrid|auto]\n"
    "                      [--bvh-width 2|4|8|16] [--simd auto|scalar|sse4|avx2|avx512]\n"
    "                      [--threads N] [--min-time SECONDS] [-o FILE.hits] [--json] [--stats]\n"
    "  lanes bench-simd [MESH.obj] [--threads N] [--out-dir DIR] [--width W] [--height H]\n"
    "                   [--bvh-width 2|4|8|16] [--triangles N] [--min-time SECONDS]\n"
    "  lanes warptest WARP [--alpha A] [--kd K] [--theta DEG] [--pdf WARP] [--samples N]\n"
    "                      [--resolution R] [--seed N] [--level L] [--json]\n"
    "      WARP: square, tent, disk, uniform_sphere, uniform_hemisphere, cosine_hemisphere,\n"
    "            beckmann, ggx_vndf, microfacet_brdf (exit 0 when the chi-square test passes)\n"
    "  lanes --help | --version\n";

// Ctrl-C during a render: the first asks the renderer to stop (the partial image is then
// written under its own name), a second one quits at once. Only async-signal-safe calls
// here: a lock-free atomic, write(2) and _exit(2).
static_assert(std::atomic<bool>::is_always_lock_free);
std::atomic<bool> g_interrupted{false};
extern "C" void OnInterrupt(int) {
  if (g_interrupted.exchange(true)) ::_exit(130);
  static const char kMessage[] =
      "\nlanes: interrupted; stopping (the partial image will be written; Ctrl-C again quits now)\n";
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
}

/// Installs OnInterrupt for SIGINT for the lifetime of the object, then restores the default.
class InterruptHandler {
 public:
  InterruptHandler() {
    g_interrupted.store(false);
    struct sigaction action {};
    action.sa_handler = OnInterrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;  // file writes in progress go on rather than fail with EINTR
    ::sigaction(SIGINT, &action, &previous_);
  }
  ~InterruptHandler() { ::sigaction(SIGINT, &previous_, nullptr); }
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;

 private:
  struct sigaction previous_ {};
};

struct RenderArgs {
  std::string scene, output, stats_json;
  int spp = 0, threads = 0;
  uint64_t seed = 0;
  bool quiet = false;
  AovRequest aovs;
};

/// Takes the value after option `args[i]`, advancing i.
std::string TakeValue(const std::vector<std::string>& args, size_t& i) {
  if (i + 1 >= args.size()) throw UsageError{args[i] + " needs a value"};
  return args[++i];
}

RenderArgs ParseRenderArgs(const std::vector<std::string>& args) {
  RenderArgs r;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-o" || a == "--output") r.output = TakeValue(args, i);
    else if (a == "--spp") r.spp = int(ParseIntegerOption(a, TakeValue(args, i), 1, kMaxSampleCount));
    else if (a == "--threads") r.threads = int(ParseIntegerOption(a, TakeValue(args, i), 1, 4096));
    else if (a == "--seed") r.seed = ParseSeedOption(a, TakeValue(args, i));
    else if (a == "--stats-json") r.stats_json = TakeValue(args, i);
    else if (a == "--aov") {
      std::string error;
      if (!ParseAovList(TakeValue(args, i), &r.aovs, &error)) throw UsageError{"--aov: " + error};
    }
    else if (a == "--quiet" || a == "-q") r.quiet = true;
    else if (a == "--no-gui") {}  // Nori's flag: lanes never opens a window
    else if (!a.empty() && a[0] == '-') throw UsageError{"unknown option '" + a + "'"};
    else if (r.scene.empty()) r.scene = a;
    else throw UsageError{"more than one scene given ('" + r.scene + "' and '" + a + "')"};
  }
  if (r.scene.empty()) throw UsageError{"no scene file given"};
  return r;
}

/// The EXR and PNG paths: next to the scene (name.xml -> name.exr, name.png), or -o's stem.
/// An interrupted render's pair is name.partial.exr and name.partial.png instead, so a partial
/// image never takes (or replaces) the final names.
std::pair<std::string, std::string> OutputPaths(const RenderArgs& args, bool partial = false) {
  std::filesystem::path base = args.output.empty() ? std::filesystem::path(args.scene) : std::filesystem::path(args.output);
  const std::string ext = base.extension().string();
  if (args.output.empty() || ext == ".exr" || ext == ".png" || ext == ".EXR" || ext == ".PNG") base.replace_extension();
  const std::string stem = base.string() + (partial ? ".partial" : "");
  return {stem + ".exr", stem + ".png"};
}

void WriteTextFile(const std::string& path, const std::string& text) {
  WriteFileAtomically(path, [&](std::ostream& out) { return bool(out << text << "\n"); });
}

std::optional<tbb::global_control> LimitThreads(int threads) {
  if (threads <= 0) return std::nullopt;
  return std::optional<tbb::global_control>(std::in_place, tbb::global_control::max_allowed_parallelism,
                                            size_t(threads));
}

int ThreadsInUse() {
  return int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

int RunRender(const std::vector<std::string>& argv_rest) {
  const RenderArgs args = ParseRenderArgs(argv_rest);
  if (args.quiet) SetWarningsEnabled(false);
  auto thread_limit = LimitThreads(args.threads);
  const auto [exr_path, png_path] = OutputPaths(args);

  Timer load_timer;
  std::unique_ptr<SceneNode> root = ReadSceneFile(args.scene);
  if (root->tag == "test") {
    // Nori's statistical tests: exit status 1 when any test fails.
    return RunStatisticalTest(*root, args.scene, args.seed, args.quiet) == 0 ? 0 : 1;
  }
  Scene scene = AssembleScene(*root, args.scene);
  const double load_ms = load_timer.Milliseconds();
  uint64_t dropped = 0;
  for (const MeshSoA& m : scene.meshes) dropped += m.dropped_degenerate;

  scene.BuildAccel();
  const BvhStats& bvh = scene.accel->stats();

  // Held until the image is written, so that a second Ctrl-C while the partial image is
  // being saved still quits at once (leaving at most the writer's temporaries).
  InterruptHandler interrupt_handler;
  ProgressBar bar("rendering", !args.quiet);
  RenderOptions options;
  options.spp = args.spp;
  options.seed = args.seed;
  options.cancel = &g_interrupted;
  options.aovs = args.aovs;
  options.progress = [&bar](double f) { bar.Update(f); };
  RenderResult result = Render(scene, options);
  if (!result.cancelled) bar.Finish();  // a cancelled bar stays where it stopped, not at 100%
  // The requested AOVs go into the EXR, the partial one included.
  std::vector<ImageLayer> layers;
  if (args.aovs.albedo) layers.push_back({"albedo", {"R", "G", "B"}, std::move(result.albedo)});
  if (args.aovs.normal) layers.push_back({"normal", {"X", "Y", "Z"}, std::move(result.normal)});
  if (args.aovs.depth) layers.push_back({"depth", {"Z"}, std::move(result.depth)});
  if (result.cancelled) {
    const auto [partial_exr, partial_png] = OutputPaths(args, /*partial=*/true);
    RgbImage partial{result.width, result.height, std::move(result.rgb)};
    try {
      WriteImagePair(partial_exr, partial_png, partial, layers);
    } catch (const Error& e) {
      // Still an interruption (130), not bad input: say why the partial image is missing.
      std::fprintf(stderr, "lanes: interrupted; the partial image could not be written: %s\n", e.what());
      return 130;
    }
    std::fprintf(stderr,
                 "lanes: interrupted after %d of %d tiles; partial image written to %s and %s "
                 "(unrendered tiles are black); %s was not written\n",
                 result.complete_tiles, result.tiles, partial_exr.c_str(), partial_png.c_str(),
                 exr_path.c_str());
    return 130;
  }

  RgbImage image{result.width, result.height, std::move(result.rgb)};
  WriteImagePair(exr_path, png_path, image, layers);

  const SimdTarget simd = ActiveSimdTarget();
  const double mrays = result.render_ms > 0 ? double(result.rays) / (result.render_ms * 1e3) : 0.0;
  JsonObject json;
  json.Add("scene", args.scene);
  json.Add("load_ms", load_ms);
  json.Add("render_ms", result.render_ms);
  AddBvhStats(bvh, &json);
  json.Add("meshes", uint64_t(scene.meshes.size()));
  json.Add("degenerate_dropped", dropped);
  json.Add("width", result.width);
  json.Add("height", result.height);
  json.Add("spp", result.spp);
  json.Add("seed", args.seed);
  json.Add("integrator", scene.integrator->name());
  json.Add("filter", scene.filter.name());
  json.Add("rays", result.rays);
  json.Add("mrays_per_s", mrays);
  json.Add("threads", ThreadsInUse());
  json.Add("simd", simd.name);
  json.Add("lanes", simd.float_lanes);
  json.Add("exr", exr_path);
  json.Add("png", png_path);
  if (!args.stats_json.empty()) WriteTextFile(args.stats_json, json.ToString());

  if (!args.quiet) {
    std::printf("scene    %s\n", args.scene.c_str());
    std::printf("load     %9.1f ms  %zu mesh%s, %s triangles (%s degenerate dropped)\n", load_ms,
                scene.meshes.size(), scene.meshes.size() == 1 ? "" : "es",
                GroupDigits(scene.TriangleCount()).c_str(), GroupDigits(dropped).c_str());
    std::printf("build    %9.1f ms  %s\n", bvh.build_ms, FormatBvhStats(bvh).c_str());
    std::printf("render   %9.1f ms  %dx%d, %d spp, %s, %s filter, %d threads, SIMD %s (%d float lanes)\n",
                result.render_ms, result.width, result.height, result.spp, scene.integrator->name(),
                scene.filter.name(), ThreadsInUse(), simd.name.c_str(), simd.float_lanes);
    std::printf("rays     %s rays, %.2f Mrays/s\n", GroupDigits(result.rays).c_str(), mrays);
    std::printf("output   %s, %s\n", exr_path.c_str(), png_path.c_str());
  }
  return 0;
}

int RunBvh(const std::vector<std::string>& args) {
  std::string mesh_path;
  int threads = 0;
  int bvh_width = AccelOptions{}.bvh_width;  // the renderer's tree unless asked otherwise
  std::string simd = "auto";
  bool json_out = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--threads") threads = int(ParseIntegerOption(a, TakeValue(args, i), 1, 4096));
    else if (a == "--bvh-width") bvh_width = ParseBvhWidthOption(a, TakeValue(args, i));
    else if (a == "--simd") simd = TakeValue(args, i);
    else if (a == "--json") json_out = true;
    else if (!a.empty() && a[0] == '-') throw UsageError{"unknown option '" + a + "'"};
    else if (mesh_path.empty()) mesh_path = a;
    else throw UsageError{"more than one mesh given"};
  }
  if (mesh_path.empty()) throw UsageError{"no mesh file given"};
  ApplySimdOption("--simd", simd);
  auto thread_limit = LimitThreads(threads);
  Timer load_timer;
  MeshSoA mesh = LoadObj(mesh_path);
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
    json.Add("threads", ThreadsInUse());
    std::printf("%s\n", json.ToString().c_str());
  } else {
    std::printf("mesh     %s\n", mesh_path.c_str());
    std::printf("load     %9.1f ms  %s triangles (%s degenerate dropped)\n", load_ms,
                GroupDigits(mesh.TriangleCount()).c_str(), GroupDigits(mesh.dropped_degenerate).c_str());
    std::printf("build    %9.1f ms  %d threads\n", s.build_ms, ThreadsInUse());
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
    if (command == "render") return RunRender(rest);
    if (command == "bvh") return RunBvh(rest);
    if (command == "rays") return RunRaysCommand(rest);
    if (command == "trace") return RunTraceCommand(rest);
    if (command == "bench-simd") return RunBenchSimdCommand(rest);
    if (command == "warptest") return RunWarptestCommand(rest);
    // Nori-style `lanes scene.xml [--no-gui]`: any argument list naming an .xml file renders it.
    for (const std::string& a : args)
      if (a.size() > 4 && a.compare(a.size() - 4, 4, ".xml") == 0) return RunRender(args);
    throw UsageError{"unknown command '" + command + "'"};
  } catch (const UsageError& e) {
    std::fprintf(stderr, "lanes: %s\n%s", e.message.c_str(), kUsage);
    return 2;
  } catch (const Error& e) {
    std::fprintf(stderr, "lanes: error: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "lanes: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lanes: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace lanes
