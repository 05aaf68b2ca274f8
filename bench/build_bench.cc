// BVH build benchmarks: lanes at every width and Embree (rtcCommitScene, medium quality) on
// the same meshes, at 1 and 2 threads. Each benchmark first checks that a tree built this way
// answers the mesh's primary reference rays, then times the build call alone; lanes's
// vs_embree is over Embree builds interleaved with its own.
#include <benchmark/benchmark.h>
#include <oneapi/tbb/global_control.h>

#include <chrono>
#include <exception>

#include "bench/bench_modes.h"

namespace lanes::bench {
namespace {

constexpr int kThreadCounts[] = {1, 2};

void SetBuildCounters(benchmark::State& state, const MeshSoA& mesh, const std::vector<double>& ms, int threads) {
  const double median = Median(ms);
  state.counters["build_ms"] = median;
  state.counters["Mtris/s"] = median > 0 ? double(mesh.TriangleCount()) / (median * 1e3) : 0.0;
  state.counters["threads"] = threads;
}

void BuildLanes(benchmark::State& state, const MeshSpec& spec, int bvh_width, int threads) {
  try {
    MeshInputs& in = InputsFor(spec);
    const MeshSoA& mesh = in.mesh();
    const TraceWork& work = in.work(RayKind::kPrimary);  // made before the thread limit applies
    const ReferenceSubset& reference = in.reference(RayKind::kPrimary);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    const MeshSoA* list[] = {&mesh};
    int built_width = 0;
    {
      const Accel accel = Accel::Build(list, AccelOptions{bvh_width});
      built_width = accel.stats().bvh_width;
      state.counters["bytes_per_tri"] = double(accel.stats().bvh_bytes) / double(mesh.TriangleCount());
      TraceResults results;
      TracePass(accel, work, TraceKernel::kAuto, &results);
      const CheckResult check = CheckTrace(work, results, reference);
      if (!check.ok) {
        state.SkipWithError(("tree answers wrongly: " + check.message).c_str());
        return;
      }
    }
#if defined(LANES_HAVE_EMBREE)
    // Embree's build of the same mesh after each of ours, outside the timed span, so the
    // ratio compares builds from the same stretch of a shared, noisy machine.
    EmbreeDevice device(threads);
    std::vector<double> embree_ms;
#endif
    std::vector<double> ms;
    for (auto _ : state) {
      {
        const auto start = std::chrono::steady_clock::now();
        const Accel accel = Accel::Build(list, AccelOptions{bvh_width});
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        state.SetIterationTime(seconds);  // the tree's destruction is not part of the build
        ms.push_back(seconds * 1e3);
        benchmark::DoNotOptimize(accel.stats().triangles);
      }
#if defined(LANES_HAVE_EMBREE)
      EmbreeScene scene(device, mesh);
      embree_ms.push_back(scene.Commit());
#endif
    }
    SetBuildCounters(state, mesh, ms, threads);
    state.counters["bvh_width"] = built_width;
#if defined(LANES_HAVE_EMBREE)
    const double peer_ms = Median(embree_ms);
    state.counters["embree_ms"] = peer_ms;
    state.counters["vs_embree"] = Median(ms) > 0 ? peer_ms / Median(ms) : 0.0;
#endif
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

#if defined(LANES_HAVE_EMBREE)
void BuildEmbree(benchmark::State& state, const MeshSpec& spec, int threads) {
  try {
    MeshInputs& in = InputsFor(spec);
    const MeshSoA& mesh = in.mesh();
    const TraceWork& work = in.work(RayKind::kPrimary);
    const ReferenceSubset& reference = in.reference(RayKind::kPrimary);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    EmbreeDevice device(threads);
    {
      EmbreeScene scene(device, mesh);
      scene.Commit();
      state.counters["bytes_per_tri"] = double(scene.bvh_bytes()) / double(mesh.TriangleCount());
      TraceResults results;
      EmbreeTracePass(scene, work, 1, &results);
      const CheckResult check = CheckHits(
          reference, false, [&](size_t ray, float* t, uint32_t* prim) { ResultOf(work, results, ray, t, prim); },
          kEmbreeTolerance);
      if (!check.ok) {
        state.SkipWithError(("Embree answers wrongly: " + check.message).c_str());
        return;
      }
    }
    std::vector<double> ms;
    for (auto _ : state) {
      EmbreeScene scene(device, mesh);  // copying the mesh in is not part of the build
      const double commit_ms = scene.Commit();
      state.SetIterationTime(commit_ms * 1e-3);
      ms.push_back(commit_ms);
    }
    SetBuildCounters(state, mesh, ms, threads);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}
#endif

}  // namespace

void RegisterBuildBenchmarks(const std::vector<MeshSpec>& meshes) {
  for (const MeshSpec& spec : meshes)
    for (int threads : kThreadCounts) {
      const std::string suffix = "/threads:" + std::to_string(threads);
#if defined(LANES_HAVE_EMBREE)
      benchmark::RegisterBenchmark(("Build/embree/" + spec.name + suffix).c_str(),
                                   [spec, threads](benchmark::State& s) { BuildEmbree(s, spec, threads); })
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
#endif
      for (int width : kBvhWidths)
        benchmark::RegisterBenchmark(("Build/lanes/" + spec.name + "/bvh:" + std::to_string(width) + suffix).c_str(),
                                     [spec, width, threads](benchmark::State& s) { BuildLanes(s, spec, width, threads); })
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
    }
}

}  // namespace lanes::bench
