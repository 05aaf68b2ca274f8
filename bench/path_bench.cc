// --path-table: path-tracing speed, the wavefront design against a plain single-ray loop.
// Both run the same integrator on the same scene with the same per-sample random streams;
// the only difference is how many camera samples travel together (4096 or 1), so the two
// images must agree up to float summation order, which is checked before timing counts.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include "bench/bench_inputs.h"
#include "bench/bench_modes.h"
#include "core/error.h"
#include "core/timer.h"
#include "render/integrators/integrator.h"
#include "render/renderer.h"
#include "render/assembly/scene_loader.h"
#include "simd/simd_targets.h"

namespace lanes::bench {
namespace {

namespace fs = std::filesystem;

/// The repository's scenes folder, found from this file's own path (<source>/bench/...).
fs::path SourceScenes() { return fs::path(SourceDir()) / "scenes"; }

/// The Cornell box with the two blocks replaced by the Stanford dragon (871k triangles),
/// written to a temporary directory; empty if the shared meshes are absent.
std::string WriteDragonBox(const fs::path& dir) {
  const std::string shared = SharedDir();
  if (shared.empty()) return "";
  const fs::path dragon = fs::path(shared) / "scenes/dragon/dragon_vrip.obj";
  if (!fs::is_regular_file(dragon)) return "";
  const fs::path cornell = SourceScenes() / "cornell";
  std::ifstream in(cornell / "cornell.xml");
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto replace_mesh = [&](const std::string& file, const std::string& with) {
    const size_t at = xml.find("value=\"" + file + "\"");
    const size_t start = xml.rfind("<mesh", at), end = xml.find("</mesh>", at) + 7;
    xml.replace(start, end - start, with);
  };
  replace_mesh("tall_block.obj", "");
  // The dragon's bounds are about 0.2 × 0.15 × 0.09: scaled 15× and set on the floor.
  replace_mesh("short_block.obj", "<mesh type=\"obj\"><string name=\"filename\" value=\"" + dragon.string() +
                                      "\"/><transform name=\"toWorld\"><scale value=\"15,15,15\"/>"
                                      "<translate value=\"2.87,-0.79,2.87\"/></transform>"
                                      "<bsdf type=\"microfacet\"><float name=\"alpha\" value=\"0.2\"/>"
                                      "<color name=\"kd\" value=\"0.4,0.3,0.1\"/></bsdf></mesh>");
  for (const char* obj : {"floor.obj", "left.obj", "right.obj", "light.obj"}) {
    const std::string from = std::string("value=\"") + obj + "\"";
    xml.replace(xml.find(from), from.size(), "value=\"" + (cornell / obj).string() + "\"");
  }
  const fs::path path = dir / "dragon-box.xml";
  std::ofstream(path) << xml;
  return path.string();
}

struct Timed {
  RenderResult result;
  double ms = 0;
};

Timed RenderWith(const Scene& scene, int spp, int batch_samples) {
  RenderOptions options;
  options.spp = spp;
  options.batch_samples = batch_samples;
  Timed t;
  t.result = Render(scene, options);
  t.ms = t.result.render_ms;
  return t;
}

/// Mean |a − b| over the image relative to the image's mean: float-order noise only.
double RelativeDifference(const std::vector<float>& a, const std::vector<float>& b) {
  double diff = 0, sum = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    diff += std::fabs(double(a[i]) - b[i]);
    sum += std::fabs(double(a[i]));
  }
  return sum > 0 ? diff / sum : (diff > 0 ? 1.0 : 0.0);
}

}  // namespace

int RunPathTableMode(const std::vector<std::string>& args) {
  int threads = 2, spp = 16;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--threads" && i + 1 < args.size()) threads = std::stoi(args[++i]);
    else if (args[i] == "--spp" && i + 1 < args.size()) spp = std::stoi(args[++i]);
    else {
      std::fprintf(stderr, "lanes_bench --path-table [--threads N] [--spp N]: unknown argument '%s'\n", args[i].c_str());
      return 2;
    }
  }
  if (threads < 1 || spp < 1) return 2;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
  const fs::path tmp = fs::temp_directory_path() / ("lanes-path-bench-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  std::vector<std::pair<std::string, std::string>> scenes = {{"cornell", (SourceScenes() / "cornell/cornell.xml").string()}};
  if (const std::string dragon = WriteDragonBox(tmp); !dragon.empty()) scenes.push_back({"dragon-box", dragon});

  const SimdTarget simd = ActiveSimdTarget();
  std::printf("path tracing, %d spp, %d threads, %s (%d lanes); rays = camera + bounce + shadow rays\n", spp, threads,
              simd.name.c_str(), simd.float_lanes);
  std::printf("%-11s %10s %-10s %-12s %10s %10s %8s\n", "scene", "triangles", "integrator", "design", "render ms",
              "Mrays/s", "speed-up");
  int status = 0;
  for (const auto& [name, path] : scenes) {
    try {
      Scene scene = LoadScene(path);
      scene.BuildAccel();
      const Timed wavefront = RenderWith(scene, spp, 4096);
      const Timed single = RenderWith(scene, spp, 1);
      const double difference = RelativeDifference(wavefront.result.rgb, single.result.rgb);
      if (!(difference < 1e-3)) {
        std::fprintf(stderr, "%s: the two designs' images differ by %.3g (relative): not timing a wrong answer\n",
                     name.c_str(), difference);
        status = 1;
        continue;
      }
      for (const Timed* t : {&wavefront, &single}) {
        const double mrays = double(t->result.rays) / (t->ms * 1e3);
        std::printf("%-11s %10llu %-10s %-12s %10.1f %10.2f %8.2f\n", name.c_str(),
                    (unsigned long long)scene.TriangleCount(), scene.integrator->name(),
                    t == &wavefront ? "wavefront" : "single-ray", t->ms, mrays, single.ms / t->ms);
      }
    } catch (const Error& e) {
      std::fprintf(stderr, "%s\n", e.what());
      status = 1;
    }
  }
  std::error_code ignored;
  fs::remove_all(tmp, ignored);
  return status;
}

}  // namespace lanes::bench
