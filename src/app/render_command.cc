// `lanes render`: load, build, render, write the EXR/PNG pair and the statistics.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/arguments.h"
#include "app/cli.h"
#include "app/commands.h"
#include "app/json_writer.h"
#include "app/progress_bar.h"
#include "app/render_team.h"
#include "app/stats_report.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/group_digits.h"
#include "core/input_recorder.h"
#include "core/log.h"
#include "core/timer.h"
#include "harness/ttest_runner.h"
#include "io/image_io.h"
#include "render/assembly/scene_loader.h"
#include "render/integrators/integrator.h"
#include "render/renderer.h"
#include "render/result_layers.h"
#include "render/samplers/sampler_desc.h"
#include "scene/scene_node.h"
#include "scene/xml_reader.h"
#include "simd/simd_targets.h"

namespace lanes {
namespace {

// Ctrl-C or SIGTERM during a render: the first asks the renderer to stop (the partial image
// is then written under its own name), a second one quits at once. mpirun turns a Ctrl-C into
// SIGTERM for every rank, so both signals mean the same. Only async-signal-safe calls here:
// lock-free atomics, write(2) and _exit(2).
static_assert(std::atomic<bool>::is_always_lock_free);
std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_announce_interrupt{true};  // false on MPI ranks other than 0: one message a job
extern "C" void OnInterrupt(int) {
  if (g_interrupted.exchange(true)) ::_exit(130);
  static const char kMessage[] =
      "\nlanes: interrupted; stopping (the partial image will be written; Ctrl-C again quits now)\n";
  if (g_announce_interrupt.load()) [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
}

/// Installs OnInterrupt for SIGINT and SIGTERM for the lifetime of the object, then restores
/// what was there.
class InterruptHandler {
 public:
  InterruptHandler() {
    g_interrupted.store(false);
    struct sigaction action {};
    action.sa_handler = OnInterrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;  // file writes in progress go on rather than fail with EINTR
    ::sigaction(SIGINT, &action, &previous_int_);
    ::sigaction(SIGTERM, &action, &previous_term_);
  }
  ~InterruptHandler() {
    ::sigaction(SIGINT, &previous_int_, nullptr);
    ::sigaction(SIGTERM, &previous_term_, nullptr);
  }
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;

 private:
  struct sigaction previous_int_ {}, previous_term_ {};
};

struct RenderArgs {
  std::string scene, output, stats_json;
  int spp = 0, threads = 0;
  uint64_t seed = 0;
  std::optional<SamplerKind> sampler;  ///< --sampler: instead of the scene's
  bool quiet = false;
  AovRequest aovs;
  PixelWindow crop;  ///< empty: the whole frame
  SceneDefines defines;  ///< -D name=value, for Mitsuba scenes' parameters
  TileDispatch tile_dispatch = TileDispatch::kRankZero;  // under MPI only; alone it changes nothing
};

RenderArgs ParseRenderArgs(const std::vector<std::string>& args) {
  RenderArgs r;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-o" || a == "--output") r.output = TakeArgValue(args, i);
    else if (a == "--spp") r.spp = int(ParseIntegerOption(a, TakeArgValue(args, i), 1, kMaxSampleCount));
    else if (a == "--threads") r.threads = int(ParseIntegerOption(a, TakeArgValue(args, i), 1, 4096));
    else if (a == "--seed") r.seed = ParseSeedOption(a, TakeArgValue(args, i));
    else if (a == "--stats-json") r.stats_json = TakeArgValue(args, i);
    else if (a == "--sampler") {
      const std::string v = TakeArgValue(args, i);
      r.sampler = ParseSamplerKind(v);
      if (!r.sampler) throw UsageError{"--sampler: '" + v + "' is none of " + SamplerKindNames()};
    }
    else if (a == "--crop") r.crop = ParseCropOption(a, TakeArgValue(args, i));
    else if (a == "--tile-dispatch") {
      const std::string v = TakeArgValue(args, i);
      if (v == "rank0") r.tile_dispatch = TileDispatch::kRankZero;
      else if (v == "counter") r.tile_dispatch = TileDispatch::kCounter;
      else throw UsageError{"--tile-dispatch: '" + v + "' is neither rank0 nor counter"};
    }
    else if (a == "--aov") {
      std::string error;
      if (!ParseAovList(TakeArgValue(args, i), &r.aovs, &error)) throw UsageError{"--aov: " + error};
    }
    else if (a == "-D" || (a.size() > 2 && a.compare(0, 2, "-D") == 0)) {
      // Mitsuba's spelling: -D name=value, or -Dname=value.
      const std::string d = a == "-D" ? TakeArgValue(args, i) : a.substr(2);
      const size_t eq = d.find('=');
      if (eq == std::string::npos || eq == 0) throw UsageError{"-D: expected name=value, got '" + d + "'"};
      r.defines.emplace_back(d.substr(0, eq), d.substr(eq + 1));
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

/// Load, build, render, write: the command's steps, on this process alone or as one rank.
int RenderSteps(RenderTeam& team, const RenderArgs& args) {
  if (args.quiet || !team.is_root()) SetWarningsEnabled(false);
  g_announce_interrupt = team.is_root();
  auto thread_limit = LimitThreadCount(args.threads);
  const auto [exr_path, png_path] = OutputPaths(args);

  Timer load_timer;
  std::unique_ptr<SceneNode> root;
  Scene scene;
  team.Load([&] {
    InputRecorder inputs;  // every file the load reads, for the scene's input hash
    root = ReadSceneFile(args.scene, args.defines);
    if (root->tag == "test") return;
    scene = AssembleScene(*root, args.scene);
    scene.input_hash = inputs.Hash();
  }, [&] { return scene.input_hash; });
  if (root->tag == "test") {
    // Nori's statistical tests: exit status 1 when any test fails. Under MPI, rank 0 runs them.
    if (!team.is_root()) return 0;
    return RunStatisticalTest(*root, args.scene, args.seed, args.quiet) == 0 ? 0 : 1;
  }
  // The frame's size is known only now.
  if (!args.crop.empty()) CheckCropInFrame("--crop", args.crop, scene.camera.width(), scene.camera.height());
  const double load_ms = load_timer.Milliseconds();
  uint64_t dropped = 0;
  for (const MeshSoA& m : scene.meshes) dropped += m.dropped_degenerate;

  team.Build(scene);
  const BvhStats& bvh = scene.accel->stats();

  // Held until the image is written, so that a second Ctrl-C while the partial image is
  // being saved still quits at once (leaving at most the writer's temporaries).
  InterruptHandler interrupt_handler;
  ProgressBar bar("rendering", !args.quiet && team.is_root());
  RenderOptions options;
  options.spp = args.spp;
  options.seed = args.seed;
  options.sampler = args.sampler;
  options.cancel = &g_interrupted;
  options.aovs = args.aovs;
  options.aovs.albedo |= scene.aovs.albedo;
  options.aovs.normal |= scene.aovs.normal;
  options.aovs.depth |= scene.aovs.depth;
  options.crop = args.crop;
  options.progress = [&bar](double f) { bar.Update(f); };
  RenderResult result = team.Render(scene, options, ActiveThreadCount(), args.tile_dispatch);
  if (!result.cancelled) bar.Finish();  // a cancelled bar stays where it stopped, not at 100%
  // The requested AOVs go into the EXR, the partial one included.
  // A pass both the scene and --aov ask for is written once, under the scene's name. An rgba
  // film's alpha and a moment integrator's moments go there too.
  AovNames names;
  if (scene.aovs.albedo) names.albedo = scene.aov_names.albedo;
  if (scene.aovs.normal) names.normal = scene.aov_names.normal;
  if (scene.aovs.depth) {
    names.depth = scene.aov_names.depth;
    names.depth_channel = scene.aov_names.depth_channel;
  }
  const std::vector<ImageLayer> layers = TakeResultLayers(&result, options.aovs, names);
  // What `lanes merge` checks: the crop's place in the frame and the render it belongs to.
  const ExrHeader header{PixelWindow{0, 0, result.width, result.height}, result.window,
                         RenderStamp{scene.input_hash, result.spp, args.seed, result.cancelled}};
  if (result.cancelled) {
    const auto [partial_exr, partial_png] = OutputPaths(args, /*partial=*/true);
    RgbImage partial{result.window.width(), result.window.height(), std::move(result.rgb)};
    try {
      WriteImagePair(partial_exr, partial_png, partial, layers, header);
    } catch (const Error& e) {
      // Still an interruption (130), not bad input: say why the partial image is missing.
      std::fprintf(stderr, "lanes: interrupted; the partial image could not be written: %s\n", e.what());
      return 130;
    }
    const std::string note = team.StopNote();
    std::fprintf(stderr,
                 "lanes: interrupted after %d of %d tiles; partial image written to %s and %s "
                 "(unrendered tiles are black); %s was not written%s%s\n",
                 result.complete_tiles, result.tiles, partial_exr.c_str(), partial_png.c_str(),
                 exr_path.c_str(), note.empty() ? "" : "; ", note.c_str());
    return 130;
  }

  RgbImage image{result.window.width(), result.window.height(), std::move(result.rgb)};
  WriteImagePair(exr_path, png_path, image, layers, header);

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
  json.Add("sampler", SamplerKindName(args.sampler.value_or(scene.sampler.kind)));
  json.Add("seed", args.seed);
  json.Add("integrator", scene.integrator->name());
  json.Add("filter", scene.filter.name());
  json.Add("rays", result.rays);
  json.Add("mrays_per_s", mrays);
  json.Add("threads", ActiveThreadCount());
  team.AddStats(&json);
  json.Add("simd", simd.name);
  json.Add("lanes", simd.float_lanes);
  json.Add("exr", exr_path);
  json.Add("png", png_path);
  if (!args.stats_json.empty()) WriteTextFile(args.stats_json, json.ToString());

  if (!args.quiet) {
    std::printf("scene    %s\n", args.scene.c_str());
    std::string shapes = scene.shapes.empty() ? std::string()
                         : ", " + std::to_string(scene.shapes.size()) + " analytic shape" +
                               (scene.shapes.size() == 1 ? "" : "s");
    if (!scene.instances.empty())
      shapes += ", " + std::to_string(scene.instances.size()) + " instance" + (scene.instances.size() == 1 ? "" : "s") +
                " of " + std::to_string(scene.groups.size()) + " group" + (scene.groups.size() == 1 ? "" : "s");
    std::printf("load     %9.1f ms  %zu mesh%s, %s triangles (%s degenerate dropped)%s\n", load_ms,
                scene.meshes.size(), scene.meshes.size() == 1 ? "" : "es",
                GroupDigits(scene.TriangleCount()).c_str(), GroupDigits(dropped).c_str(), shapes.c_str());
    std::printf("build    %9.1f ms  %s\n", bvh.build_ms, FormatBvhStats(bvh).c_str());
    std::printf("render   %9.1f ms  %dx%d, %d spp (%s), %s, %s filter, %d threads, SIMD %s (%d float lanes)\n",
                result.render_ms, result.width, result.height, result.spp,
                SamplerKindName(args.sampler.value_or(scene.sampler.kind)), scene.integrator->name(),
                scene.filter.name(), ActiveThreadCount(), simd.name.c_str(), simd.float_lanes);
    std::printf("rays     %s rays, %.2f Mrays/s\n", GroupDigits(result.rays).c_str(), mrays);
    if (team.distributed()) std::printf("ranks    %s\n", team.Summary().c_str());
    std::printf("output   %s, %s\n", exr_path.c_str(), png_path.c_str());
  }
  return 0;
}

}  // namespace

int RunRenderCommand(const std::vector<std::string>& argv_rest) {
  const RenderArgs args = ParseRenderArgs(argv_rest);
  // Under mpirun: every rank loads and renders, rank 0 alone prints and writes.
  RenderTeam team;
  if (!team.distributed()) return RenderSteps(team, args);
  // Every rank ends together, once rank 0 has written its outputs or said what went wrong: a
  // rank that exits first with a non-zero status makes mpirun abort the job, which can kill
  // rank 0 mid-write or lose its message.
  int status = 0;
  try {
    status = RenderSteps(team, args);
  } catch (const UsageError&) {
    // Every rank sees the same mistake in the options; rank 0 says it once.
    status = team.is_root() ? ReportCurrentError() : 2;
  } catch (...) {
    status = ReportCurrentError();  // a QuietExit prints nothing: rank 0 reports for that rank
  }
  std::fflush(stderr);
  std::fflush(stdout);
  return team.EndTogether(status);
}

}  // namespace lanes
