#include "harness/simd_table.h"

#include <oneapi/tbb/task_arena.h>

#include <cstdio>

#include "core/error.h"
#include "harness/ray_sets.h"
#include "simd/simd_targets.h"

namespace lanes {
namespace {

constexpr RayKind kKinds[] = {RayKind::kPrimary, RayKind::kShadow, RayKind::kDiffuse};

}  // namespace

SimdBench PrepareSimdBench(const MeshSoA& mesh, const SimdTableOptions& options) {
  SimdBench bench;
  bench.mesh = &mesh;
  const MeshSoA* meshes[] = {&mesh};
  bench.accel.emplace(Accel::Build(meshes, AccelOptions{options.bvh_width}));
  const RaySets sets = MakeRaySets(mesh, *bench.accel, options.width, options.height, options.seed);
  for (RayKind kind : kKinds) {
    const int k = int(kind);
    bench.work[k] = PrepareTraceWork(sets.Get(kind), kind);
    bench.reference[k] = ComputeReference(mesh, bench.work[k], ReferenceBudget(mesh.TriangleCount()));
  }
  return bench;
}

SimdTable MeasureSimdTable(const SimdBench& bench, const SimdTableOptions& options) {
  SimdTable table;
  table.mesh = bench.mesh->name;
  table.triangles = bench.mesh->TriangleCount();
  table.width = options.width;
  table.height = options.height;
  table.bvh_width = bench.accel->stats().bvh_width;
  table.threads = tbb::this_task_arena::max_concurrency();
  for (const std::string& target : AvailableSimdTargetNames()) {
    LANES_CHECK(ForceSimdTarget(target));
    const SimdTarget active = ActiveSimdTarget();
    for (RayKind kind : kKinds) {
      const TraceWork& work = bench.work[int(kind)];
      for (TraceKernel kernel : AllTraceKernels(false)) {
        TraceResults results;
        TracePass(*bench.accel, work, kernel, &results);
        const CheckResult check = CheckTrace(work, results, bench.reference[int(kind)]);
        if (!check.ok) {
          ForceSimdTarget("auto");
          throw Error(std::string("check failed for ") + RayKindName(kind) + " rays, kernel " +
                      TraceKernelName(kernel) + ", SIMD " + target + ": " + check.message);
        }
        const TraceTiming timing = TimeTrace(*bench.accel, work, kernel, &results, options.timing);
        SimdTableRow row;
        row.target = target;
        row.target_name = active.name;
        row.lanes = active.float_lanes;
        row.kind = kind;
        row.kernel = kernel;
        row.mrays_per_s = timing.mrays_per_s;
        table.rows.push_back(row);
        if (options.progress) {
          char buf[160];
          std::snprintf(buf, sizeof buf, "%-7s %-8s %-8s %8.2f Mrays/s (%d passes)", target.c_str(),
                        RayKindName(kind), TraceKernelName(kernel), timing.mrays_per_s, timing.passes);
          options.progress(buf);
        }
      }
    }
  }
  ForceSimdTarget("auto");
  for (SimdTableRow& row : table.rows)
    for (const SimdTableRow& base : table.rows)
      if (base.target == "scalar" && base.kind == row.kind && base.kernel == row.kernel && base.mrays_per_s > 0)
        row.speedup_vs_scalar = row.mrays_per_s / base.mrays_per_s;
  return table;
}

}  // namespace lanes
