#include "harness/kernel_checks.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"
#include "harness/blob_mesh.h"
#include "harness/brute_force.h"
#include "harness/ray_sets.h"
#include "simd/simd_targets.h"

namespace lanes {
namespace {

constexpr RayKind kKinds[] = {RayKind::kPrimary, RayKind::kShadow, RayKind::kDiffuse};

}  // namespace

size_t ReferenceBudget(uint64_t triangles) {
  return size_t(std::clamp<double>(2e8 / double(std::max<uint64_t>(triangles, 1)), 16.0, 4096.0));
}

ReferenceSubset ComputeReference(const MeshSoA& mesh, const TraceWork& work, size_t max_rays) {
  ReferenceSubset ref;
  const size_t m = std::min(work.rays, max_rays);
  ref.rays.resize(m);
  // Evenly spread over the set, so every part of the image (and every batch) gets checked.
  for (size_t k = 0; k < m; ++k) ref.rays[k] = size_t(uint64_t(k) * work.rays / m);
  ref.t.resize(m);
  ref.prim.resize(m);
  const MeshSoA* meshes[] = {&mesh};
  tbb::parallel_for(size_t(0), m, [&](size_t k) {
    const Ray ray = work.Get(ref.rays[k]);
    if (work.occlusion()) {
      ref.t[k] = std::numeric_limits<float>::infinity();
      ref.prim[k] = BruteForceAny(meshes, ray) ? 1 : 0;
    } else {
      const TriangleHit h = BruteForceClosest(meshes, ray);
      ref.t[k] = h.t;
      ref.prim[k] = h.prim;
    }
  });
  return ref;
}

CheckResult CheckHits(const ReferenceSubset& reference, bool occlusion,
                      const std::function<void(size_t, float*, uint32_t*)>& got,
                      const CheckTolerance& tolerance) {
  CheckResult result;
  result.checked = reference.rays.size();
  std::string first;
  for (size_t k = 0; k < reference.rays.size(); ++k) {
    float t;
    uint32_t prim;
    got(reference.rays[k], &t, &prim);
    const float ref_t = reference.t[k];
    const uint32_t ref_prim = reference.prim[k];
    bool same;
    if (occlusion) {
      same = (prim != 0) == (ref_prim != 0);
    } else if (ref_prim == kInvalidPrim || prim == kInvalidPrim) {
      same = ref_prim == prim;
    } else {
      // The same triangle must give (nearly) the same distance; another triangle only at a tie.
      same = std::fabs(double(t) - double(ref_t)) <= tolerance.t_tolerance * std::max(1e-30, std::fabs(double(ref_t)));
    }
    if (same) continue;
    if (result.mismatches++ == 0) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "ray %zu: expected prim %u t %.9g, got prim %u t %.9g",
                    reference.rays[k], ref_prim, double(ref_t), prim, double(t));
      first = buf;
    }
  }
  result.ok = double(result.mismatches) <= tolerance.max_mismatch_fraction * double(result.checked);
  if (result.mismatches > 0)
    result.message = std::to_string(result.mismatches) + " of " + std::to_string(result.checked) +
                     " checked rays disagree with the reference; first: " + first;
  return result;
}

CheckResult CheckTrace(const TraceWork& work, const TraceResults& results, const ReferenceSubset& reference) {
  return CheckHits(reference, work.occlusion(), [&](size_t ray, float* t, uint32_t* prim) {
    ResultOf(work, results, ray, t, prim);
  });
}

std::vector<TraceKernel> AllTraceKernels(bool with_auto) {
  std::vector<TraceKernel> kernels = {TraceKernel::kSingle, TraceKernel::kPacket4, TraceKernel::kPacket8,
                                      TraceKernel::kPacket16, TraceKernel::kHybrid};
  if (with_auto) kernels.push_back(TraceKernel::kAuto);
  return kernels;
}

std::vector<std::string> RunQuickChecks(const QuickCheckOptions& options, int* configurations) {
  std::vector<std::string> failures;
  int count = 0;
  const MeshSoA mesh = GenerateBlobMesh(options.triangles);
  const MeshSoA* meshes[] = {&mesh};
  TraceWork work[3];
  ReferenceSubset reference[3];
  {
    const Accel accel = Accel::Build(meshes);
    const RaySets sets = MakeRaySets(mesh, accel, options.width, options.height);
    for (RayKind kind : kKinds) {
      const int k = int(kind);
      // Small batches, so that sets of a few thousand rays still span many batches.
      work[k] = PrepareTraceWork(sets.Get(kind), kind, 256);
      reference[k] = ComputeReference(mesh, work[k], work[k].rays);
    }
  }
  for (int bvh_width : kBvhWidths) {
    const Accel accel = Accel::Build(meshes, AccelOptions{bvh_width});
    for (const std::string& target : AvailableSimdTargetNames()) {
      LANES_CHECK(ForceSimdTarget(target));
      for (RayKind kind : kKinds)
        for (TraceKernel kernel : AllTraceKernels(true)) {
          TraceResults results;
          TracePass(accel, work[int(kind)], kernel, &results);
          const CheckResult check = CheckTrace(work[int(kind)], results, reference[int(kind)]);
          ++count;
          if (!check.ok)
            failures.push_back(std::string(RayKindName(kind)) + " rays, kernel " + TraceKernelName(kernel) +
                               ", BVH width " + std::to_string(bvh_width) + ", SIMD " + target + ": " +
                               check.message);
        }
    }
  }
  ForceSimdTarget("auto");
  if (configurations) *configurations = count;
  return failures;
}

}  // namespace lanes
