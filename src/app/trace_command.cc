// `lanes trace`: times one kernel over a saved ray set, optionally saving the hits.
#include <cstdio>
#include <limits>

#include "app/commands.h"
#include "app/json_writer.h"
#include "app/stats_report.h"
#include "core/error.h"
#include "core/timer.h"
#include "geometry/mesh_file.h"
#include "io/ray_file.h"
#include "harness/bench_timer.h"
#include "harness/trace_work.h"

namespace lanes {
namespace {

struct TraceArgs {
  std::string mesh, rays, output;
  TraceKernel kernel = TraceKernel::kAuto;
  int bvh_width = AccelOptions{}.bvh_width;  // the renderer's tree unless asked otherwise
  int threads = 0;
  std::string simd = "auto";
  TimingOptions timing;
  bool json = false;
  bool walk_stats = false;
};

TraceArgs ParseTraceArgs(const std::vector<std::string>& args) {
  TraceArgs r;
  std::vector<std::string> files;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--kernel") r.kernel = ParseKernelOption(a, TakeArgValue(args, i));
    else if (a == "--bvh-width") r.bvh_width = ParseBvhWidthOption(a, TakeArgValue(args, i));
    else if (a == "--simd") r.simd = TakeArgValue(args, i);
    else if (a == "--threads") r.threads = int(ParseIntegerOption(a, TakeArgValue(args, i), 1, 4096));
    else if (a == "--min-time") r.timing.min_seconds = ParseSecondsOption(a, TakeArgValue(args, i));
    else if (a == "-o" || a == "--output") r.output = TakeArgValue(args, i);
    else if (a == "--json") r.json = true;
    else if (a == "--stats") r.walk_stats = true;
    else if (!a.empty() && a[0] == '-') throw UsageError{"unknown option '" + a + "'"};
    else files.push_back(a);
  }
  if (files.size() != 2) throw UsageError{"trace needs a mesh and a ray file (got " + std::to_string(files.size()) + " files)"};
  r.mesh = files[0];
  r.rays = files[1];
  if (r.walk_stats && r.bvh_width == 2) throw UsageError{"--stats counts the walk of a wide BVH: use --bvh-width 4, 8 or 16"};
  return r;
}

/// The hits of every record, in file order, with prims as the OBJ's triangle indices.
HitFile ToHitFile(const RayFile& rays, const TraceWork& work, const TraceResults& results, const MeshSoA& mesh) {
  HitFile out;
  out.kind = rays.kind;
  out.width = rays.width;
  out.height = rays.height;
  const bool occlusion = work.occlusion();
  out.t.assign(rays.rays.size(), std::numeric_limits<float>::infinity());
  out.prim.assign(rays.rays.size(), occlusion ? 0u : kInvalidPrim);
  for (size_t k = 0; k < work.rays; ++k) {
    float t;
    uint32_t prim;
    ResultOf(work, results, k, &t, &prim);
    const uint32_t record = work.record[k];
    out.t[record] = t;
    if (occlusion) out.prim[record] = prim;
    else if (prim != kInvalidPrim) out.prim[record] = mesh.source_triangle[prim];
  }
  return out;
}

}  // namespace

int RunTraceCommand(const std::vector<std::string>& argv_rest) {
  const TraceArgs args = ParseTraceArgs(argv_rest);
  ApplySimdOption("--simd", args.simd);
  auto thread_limit = LimitThreadCount(args.threads);

  // The ray file first: it is quick to read and the likelier one to be wrong.
  const RayFile rays = ReadRayFile(args.rays);
  const MeshSoA mesh = LoadMeshFile(args.mesh);
  const MeshSoA* list[] = {&mesh};
  const Accel accel = Accel::Build(list, AccelOptions{args.bvh_width});
  const BvhStats& bvh = accel.stats();

  const TraceWork work = PrepareTraceWork(rays.rays, rays.kind);
  TraceResults results;
  TracePass(accel, work, args.kernel, &results);  // warm-up: first-touch of outputs, caches
  const TraceTiming timing = TimeTrace(accel, work, args.kernel, &results, args.timing);

  uint64_t hits = 0;
  for (size_t k = 0; k < work.rays; ++k) {
    float t;
    uint32_t prim;
    ResultOf(work, results, k, &t, &prim);
    hits += work.occlusion() ? (prim != 0) : (prim != kInvalidPrim);
  }
  if (!args.output.empty()) WriteHitFile(args.output, ToHitFile(rays, work, results, mesh));
  WalkCounts walk;
  if (args.walk_stats)
    for (const RayBatch& batch : work.batches) walk += accel.CountWalks(batch, work.occlusion());
  const auto per_ray = [&](uint64_t n) { return walk.rays == 0 ? 0.0 : double(n) / double(walk.rays); };

  const SimdTarget simd = ActiveSimdTarget();
  if (args.json) {
    JsonObject json;
    json.Add("mesh", args.mesh);
    json.Add("rays_file", args.rays);
    json.Add("kind", RayKindName(rays.kind));
    json.Add("triangles", uint64_t(mesh.TriangleCount()));
    json.Add("records", uint64_t(work.records));
    json.Add("rays", uint64_t(work.rays));
    json.Add(work.occlusion() ? "occluded" : "hits", hits);
    json.Add("seconds", timing.median_s);
    json.Add("passes", timing.passes);
    json.Add("min_seconds", timing.min_s);
    json.Add("max_seconds", timing.max_s);
    json.Add("mrays_per_s", timing.mrays_per_s);
    json.Add("kernel", TraceKernelName(args.kernel));
    json.Add("simd", simd.name);
    json.Add("lanes", simd.float_lanes);
    json.Add("bvh_width", bvh.bvh_width);
    json.Add("bvh_width_requested", args.bvh_width);
    json.Add("build_ms", bvh.build_ms);
    json.Add("threads", ActiveThreadCount());
    if (!args.output.empty()) json.Add("hits_file", args.output);
    if (args.walk_stats) {
      json.Add("nodes_per_ray", per_ray(walk.nodes));
      json.Add("leaves_per_ray", per_ray(walk.leaves));
      json.Add("triangles_per_ray", per_ray(walk.triangles));
    }
    std::printf("%s\n", json.ToString().c_str());
    return 0;
  }
  std::printf("mesh     %s (%s triangles)\n", args.mesh.c_str(), GroupDigits(mesh.TriangleCount()).c_str());
  std::printf("rays     %s: %s, %s records, %s valid\n", args.rays.c_str(), RayKindName(rays.kind),
              GroupDigits(work.records).c_str(), GroupDigits(work.rays).c_str());
  std::printf("build    %9.1f ms  %s\n", bvh.build_ms, FormatBvhStats(bvh).c_str());
  std::printf("trace    %9.3f ms  median of %d passes (min %.3f, max %.3f ms), %d threads\n", timing.median_s * 1e3,
              timing.passes, timing.min_s * 1e3, timing.max_s * 1e3, ActiveThreadCount());
  const std::string width_note =
      bvh.bvh_width == args.bvh_width ? "" : " (asked for " + std::to_string(args.bvh_width) + ")";
  std::printf("speed    %9.2f Mrays/s  kernel %s, SIMD %s (%d float lanes), BVH width %d%s\n", timing.mrays_per_s,
              TraceKernelName(args.kernel), simd.name.c_str(), simd.float_lanes, bvh.bvh_width, width_note.c_str());
  std::printf("%s %s of %s rays\n", work.occlusion() ? "occluded" : "hits    ", GroupDigits(hits).c_str(),
              GroupDigits(work.rays).c_str());
  if (args.walk_stats)
    std::printf("walk     per ray %.2f nodes, %.2f leaves, %.2f triangles (a scalar walk in the single-ray order)\n",
                per_ray(walk.nodes), per_ray(walk.leaves), per_ray(walk.triangles));
  if (!args.output.empty()) std::printf("output   %s\n", args.output.c_str());
  return 0;
}

}  // namespace lanes
