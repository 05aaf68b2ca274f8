// lanes_bench: Google Benchmark families for BVH build and trace (with Embree 3 as the
// yardstick when it was found), plus modes that replace them:
//   lanes_bench --quick                     checks only, small inputs (what `make test` runs)
//   lanes_bench --simd-table [MESH] [...]   the SIMD width table with Embree ratios
//   lanes_bench --path-table [...]          path tracing: wavefront against a single-ray loop
//   lanes_bench --mesh-load-table MESH      load time of the mesh as OBJ, PLY and .serialized
//   lanes_bench --sampler-table [...]       samplers' relMSE at equal spp
// Any other arguments go to Google Benchmark (--benchmark_filter=..., --benchmark_min_time=...);
// --rays=WxH sets the ray image per kind (default 512x512).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench/bench_modes.h"
#include "simd/simd_targets.h"

int main(int argc, char** argv) {
  using namespace lanes::bench;
  std::vector<char*> rest = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") return RunQuickMode();
    if (a == "--simd-table") return RunSimdTableMode(std::vector<std::string>(argv + i + 1, argv + argc));
    if (a == "--mesh-load-table") return RunMeshLoadTableMode(std::vector<std::string>(argv + i + 1, argv + argc));
    if (a == "--path-table") return RunPathTableMode(std::vector<std::string>(argv + i + 1, argv + argc));
    if (a == "--sampler-table") return RunSamplerTableMode(std::vector<std::string>(argv + i + 1, argv + argc));
    if (a.rfind("--rays=", 0) == 0) {
      int w = 0, h = 0;
      if (std::sscanf(a.c_str() + 7, "%dx%d", &w, &h) != 2 || w < 1 || h < 1 || w > 8192 || h > 8192) {
        std::fprintf(stderr, "lanes_bench: --rays=WxH needs two sizes from 1 to 8192 (got '%s')\n", a.c_str());
        return 2;
      }
      Settings().width = w;
      Settings().height = h;
      continue;
    }
    rest.push_back(argv[i]);
  }
  int rest_argc = int(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  if (benchmark::ReportUnrecognizedArguments(rest_argc, rest.data())) return 2;

  const std::vector<MeshSpec> meshes = BenchMeshes();
  const std::string shared = SharedDir();
  benchmark::AddCustomContext("shared_meshes", shared.empty() ? "absent (set LANES_SHARED_DIR)" : shared);
  benchmark::AddCustomContext("rays_per_kind",
                              std::to_string(Settings().width) + "x" + std::to_string(Settings().height));
  std::string targets;
  for (const std::string& t : lanes::AvailableSimdTargetNames()) targets += (targets.empty() ? "" : ",") + t;
  benchmark::AddCustomContext("simd_targets", targets);
#if defined(LANES_HAVE_EMBREE)
  benchmark::AddCustomContext("embree", EmbreeDevice().Describe());
#else
  benchmark::AddCustomContext("embree", "not found at configure time: no Embree baselines");
#endif
  RegisterBuildBenchmarks(meshes);
  RegisterTraceBenchmarks(meshes);
  RegisterSplatBenchmarks();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
