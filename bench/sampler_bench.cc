// --sampler-table: convergence at equal spp. Each sampler renders the bundled Cornell box and
// its glossy variant at a small resolution, and its relMSE against a high-spp reference
// (independent sampler) is set beside the independent sampler's at the same spp, over the
// same seeds. relMSE is a property of the estimator, not of the machine: load does not
// change it, and it is the same for any thread count.
#include <unistd.h>

#include <tbb/global_control.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_inputs.h"
#include "bench/bench_modes.h"
#include "core/error.h"
#include "render/assembly/scene.h"
#include "render/assembly/scene_loader.h"
#include "render/renderer.h"
#include "render/samplers/sampler.h"

namespace lanes::bench {
namespace {

namespace fs = std::filesystem;

fs::path SourceScenes() { return fs::path(SourceDir()) / "scenes"; }

/// scenes/cornell/<name>.xml at size x size pixels, written to dir with absolute mesh paths.
std::string WriteSmallCornell(const fs::path& dir, const std::string& name, int size) {
  const fs::path cornell = SourceScenes() / "cornell";
  std::ifstream in(cornell / (name + ".xml"));
  if (!in) throw Error((cornell / (name + ".xml")).string() + ": cannot read");
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto replace = [&](const std::string& from, const std::string& to) {
    const size_t at = xml.find(from);
    if (at == std::string::npos) throw Error(name + ".xml: no '" + from + "' to replace");
    xml.replace(at, from.size(), to);
  };
  replace("name=\"width\" value=\"512\"", "name=\"width\" value=\"" + std::to_string(size) + "\"");
  replace("name=\"height\" value=\"512\"", "name=\"height\" value=\"" + std::to_string(size) + "\"");
  for (const char* obj : {"floor.obj", "left.obj", "right.obj", "short_block.obj", "tall_block.obj", "light.obj"})
    replace(std::string("value=\"") + obj + "\"", "value=\"" + (cornell / obj).string() + "\"");
  const fs::path path = dir / (name + ".xml");
  std::ofstream(path) << xml;
  return path.string();
}

/// Mean over pixels and channels of (x − ref)² / (ref² + 0.01) (the relMSE of pbrt's imgtool
/// and of Rousselle, Knaus and Zwicker 2011; the 0.01 keeps black pixels from dominating).
double RelMse(const std::vector<float>& image, const std::vector<float>& reference) {
  double sum = 0;
  for (size_t i = 0; i < image.size(); ++i) {
    const double d = double(image[i]) - reference[i];
    sum += d * d / (double(reference[i]) * reference[i] + 0.01);
  }
  return image.empty() ? 0 : sum / double(image.size());
}

std::vector<float> RenderImage(const Scene& scene, SamplerKind kind, int spp, uint64_t seed) {
  RenderOptions options;
  options.spp = spp;
  options.seed = seed;
  options.sampler = kind;
  return Render(scene, options).rgb;
}

}  // namespace

int RunSamplerTableMode(const std::vector<std::string>& args) {
  int threads = 2, reference_spp = 16384, size = 64, seeds = 16;
  std::vector<int> spps = {16};
  std::vector<std::string> scenes = {"cornell", "cornell_glossy"};  // in scenes/cornell/
  for (size_t i = 0; i < args.size(); ++i) {
    const auto value = [&]() { return i + 1 < args.size() ? std::stoi(args[++i]) : 0; };
    if (args[i] == "--threads") threads = value();
    else if (args[i] == "--spp" && i + 1 < args.size()) {  // one count or several, comma-separated
      spps.clear();
      std::stringstream list(args[++i]);
      for (std::string item; std::getline(list, item, ',');) spps.push_back(std::stoi(item));
    }
    else if (args[i] == "--scenes" && i + 1 < args.size()) {  // names in scenes/cornell/, comma-separated
      scenes.clear();
      std::stringstream list(args[++i]);
      for (std::string item; std::getline(list, item, ',');) scenes.push_back(item);
    }
    else if (args[i] == "--reference-spp") reference_spp = value();
    else if (args[i] == "--size") size = value();
    else if (args[i] == "--seeds") seeds = value();
    else {
      std::fprintf(stderr,
                   "lanes_bench --sampler-table [--threads N] [--spp N[,N...]] [--scenes A[,B...]] [--reference-spp N] [--size N] [--seeds N]: "
                   "unknown argument '%s'\n", args[i].c_str());
      return 2;
    }
  }
  if (threads < 1 || reference_spp < 1 || size < 1 || seeds < 1 || spps.empty() || scenes.empty()) return 2;
  for (int spp : spps)
    if (spp < 1) return 2;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
  const fs::path tmp = fs::temp_directory_path() / ("lanes-sampler-bench-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const SamplerKind kinds[] = {SamplerKind::kIndependent, SamplerKind::kStratified, SamplerKind::kMultijitter,
                               SamplerKind::kOrthogonal,  SamplerKind::kLdsampler,  SamplerKind::kZSobol};
  std::printf("relMSE at equal spp, %dx%d pixels, mean of %d seeds, against an independent %d-spp reference\n", size,
              size, seeds, reference_spp);
  std::printf("%-14s %-12s %5s %12s %16s %7s\n", "scene", "sampler", "spp", "relMSE", "independent", "gain");
  int status = 0;
  for (const std::string& name_string : scenes) {
    const char* name = name_string.c_str();
    try {
      Scene scene = LoadScene(WriteSmallCornell(tmp, name, size));
      scene.BuildAccel();
      const std::vector<float> reference = RenderImage(scene, SamplerKind::kIndependent, reference_spp, 0x5eed0000);
      std::map<int, double> independent;  // relMSE by spp: orthogonal's count may differ
      const auto mean_rel_mse = [&](SamplerKind kind, int count) {
        double sum = 0;
        for (int s = 0; s < seeds; ++s) sum += RelMse(RenderImage(scene, kind, count, uint64_t(s + 1)), reference);
        return sum / seeds;
      };
      for (int spp : spps) {
        for (SamplerKind kind : kinds) {
          const int count = MakeSampler(SamplerDesc{kind, spp}, SamplerFrame{size, size})->sample_count();
          if (!independent.count(count)) independent[count] = mean_rel_mse(SamplerKind::kIndependent, count);
          const double rel_mse = kind == SamplerKind::kIndependent ? independent[count] : mean_rel_mse(kind, count);
          std::printf("%-14s %-12s %5d %12.5f %16.5f %6.2fx\n", name, SamplerKindName(kind), count, rel_mse,
                      independent[count], independent[count] / rel_mse);
          std::fflush(stdout);  // a row at a time: the whole table takes minutes
        }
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
