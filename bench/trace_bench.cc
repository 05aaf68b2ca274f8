// Trace benchmarks: primary, shadow and diffuse rays of each mesh, for every lanes kernel,
// BVH width and SIMD target, and for Embree's single-ray and packet calls. One iteration is
// one pass over all of the kind's valid rays (batches traced in parallel); Mrays/s is from the
// median iteration, and vs_embree is that over Embree's figure for the matching call, timed
// in the same loop: each lanes pass is followed by an (untimed) Embree pass over the same
// rays, so both figures come from the same stretch of a shared, noisy machine. Before
// timing, every benchmark checks its answers against the brute-force reference.
#include <benchmark/benchmark.h>
#include <oneapi/tbb/task_arena.h>

#include <chrono>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "bench/bench_modes.h"
#include "simd/simd_targets.h"

namespace lanes::bench {
namespace {

constexpr RayKind kKinds[] = {RayKind::kPrimary, RayKind::kShadow, RayKind::kDiffuse};

double SecondsOf(const std::function<void()>& pass) {
  const auto start = std::chrono::steady_clock::now();
  pass();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Mrays/s of `rays` rays traced in the median of `seconds`.
double MraysPerSecond(size_t rays, const std::vector<double>& seconds) {
  const double median = Median(seconds);
  return median > 0 ? double(rays) / median * 1e-6 : 0.0;
}

/// Times `pass` once per iteration, runs `between` (if set) after each with the benchmark's
/// clock paused, and sets the counters both families report.
double TimeIterations(benchmark::State& state, size_t rays, const std::function<void()>& pass,
                      const std::function<void()>& between = {}) {
  std::vector<double> seconds;
  for (auto _ : state) {
    seconds.push_back(SecondsOf(pass));
    if (between) {
      state.PauseTiming();
      between();
      state.ResumeTiming();
    }
  }
  const double mrays = MraysPerSecond(rays, seconds);
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(rays));
  state.counters["Mrays/s"] = mrays;
  state.counters["rays"] = double(rays);
  state.counters["threads"] = tbb::this_task_arena::max_concurrency();
  return mrays;
}

void TraceLanes(benchmark::State& state, const MeshSpec& spec, RayKind kind, TraceKernel kernel, int bvh_width,
                const std::string& target) {
  try {
    MeshInputs& in = InputsFor(spec);
    const Accel& accel = in.accel(bvh_width);
    const TraceWork& work = in.work(kind);
    const ReferenceSubset& reference = in.reference(kind);
#if defined(LANES_HAVE_EMBREE)
    double embree[4];
    for (int i = 0; i < 4; ++i) embree[i] = in.EmbreeMrays(kind, kEmbreeWidths[i]);  // before forcing a target
#endif
    if (!ForceSimdTarget(target)) {
      state.SkipWithError(("SIMD target " + target + " is not available").c_str());
      return;
    }
    const SimdTarget active = ActiveSimdTarget();
    TraceResults results;
    TracePass(accel, work, kernel, &results);
    const CheckResult check = CheckTrace(work, results, reference);
    if (!check.ok) {
      ForceSimdTarget("auto");
      state.SkipWithError(check.message.c_str());
      return;
    }
    // The peer call is picked by Embree's figures measured before; its passes here are the
    // ones compared with.
    std::vector<double> peer_seconds;
    std::function<void()> peer_pass;  // none without Embree
#if defined(LANES_HAVE_EMBREE)
    const int peer_width = kEmbreeWidths[EmbreePeerIndex(kernel, embree)];
    const EmbreeScene& scene = in.embree();
    TraceResults peer_results;
    peer_pass = [&] {
      peer_seconds.push_back(SecondsOf([&] { EmbreeTracePass(scene, work, peer_width, &peer_results); }));
    };
#endif
    const double mrays =
        TimeIterations(state, work.rays, [&] { TracePass(accel, work, kernel, &results); }, peer_pass);
    ForceSimdTarget("auto");
    state.counters["lanes"] = active.float_lanes;
    state.counters["bvh_width"] = accel.stats().bvh_width;
    std::string label = active.name;
#if defined(LANES_HAVE_EMBREE)
    const double peer = MraysPerSecond(work.rays, peer_seconds);
    state.counters["embree_Mrays/s"] = peer;
    state.counters["vs_embree"] = peer > 0 ? mrays / peer : 0.0;
    label += " vs " + EmbreeCallName(peer_width, work.occlusion());
#else
    (void)mrays;
#endif
    state.SetLabel(label);
  } catch (const std::exception& e) {
    ForceSimdTarget("auto");
    state.SkipWithError(e.what());
  }
}

#if defined(LANES_HAVE_EMBREE)
void TraceEmbree(benchmark::State& state, const MeshSpec& spec, RayKind kind, int packet) {
  try {
    MeshInputs& in = InputsFor(spec);
    const EmbreeScene& scene = in.embree();
    const TraceWork& work = in.work(kind);
    TraceResults results;
    EmbreeTracePass(scene, work, packet, &results);
    const CheckResult check = CheckHits(
        in.reference(kind), work.occlusion(),
        [&](size_t ray, float* t, uint32_t* prim) { ResultOf(work, results, ray, t, prim); }, kEmbreeTolerance);
    if (!check.ok) {
      state.SkipWithError(check.message.c_str());
      return;
    }
    const double mrays =
        TimeIterations(state, work.rays, [&] { EmbreeTracePass(scene, work, packet, &results); });
    state.counters["mismatches"] = double(check.mismatches);
    in.RecordEmbreeMrays(kind, packet, mrays);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}
#endif

}  // namespace

void RegisterTraceBenchmarks(const std::vector<MeshSpec>& meshes) {
  const std::vector<std::string> targets = AvailableSimdTargetNames();
  for (const MeshSpec& spec : meshes) {
#if defined(LANES_HAVE_EMBREE)
    for (RayKind kind : kKinds)
      for (int packet : kEmbreeWidths)
        benchmark::RegisterBenchmark(("Trace/embree/" + spec.name + "/" + RayKindName(kind) + "/" +
                                      EmbreeCallName(packet, IsOcclusionKind(kind)))
                                         .c_str(),
                                     [spec, kind, packet](benchmark::State& s) { TraceEmbree(s, spec, kind, packet); })
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
#endif
    // Width outermost: the inputs keep one tree at a time.
    for (int width : kBvhWidths)
      for (RayKind kind : kKinds)
        for (TraceKernel kernel : AllTraceKernels(true))
          for (const std::string& target : targets)
            benchmark::RegisterBenchmark(("Trace/lanes/" + spec.name + "/" + RayKindName(kind) + "/" +
                                          TraceKernelName(kernel) + "/bvh:" + std::to_string(width) + "/simd:" + target)
                                             .c_str(),
                                         [spec, kind, kernel, width, target](benchmark::State& s) {
                                           TraceLanes(s, spec, kind, kernel, width, target);
                                         })
                ->UseRealTime()
                ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace lanes::bench
