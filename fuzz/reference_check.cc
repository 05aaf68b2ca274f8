#include "fuzz/reference_check.h"

#include <cstdio>
#include <vector>

#include "harness/brute_force.h"
#include "core/error.h"
#include "simd/traverse.h"

namespace lanes::fuzz {
namespace {

constexpr int kWidths[] = {2, 4, 8, 16};
/// Each kernel, and the automatic one on the rays promised as runs of 32 through one pixel
/// (TraceOptions::coherent_run), which makes it trace 32-ray packets; the hits must not change.
struct KernelRun {
  TraceKernel kernel;
  uint32_t coherent_run;
};
constexpr KernelRun kKernels[] = {{TraceKernel::kSingle, 0},   {TraceKernel::kPacket4, 0},
                                  {TraceKernel::kPacket8, 0},  {TraceKernel::kPacket16, 0},
                                  {TraceKernel::kHybrid, 0},   {TraceKernel::kAuto, kHybrid32Rays}};

void Report(const char* query, int width, TraceKernel kernel, const RayBatch& rays, size_t i,
            const HitBatch& got, const RayVerdict& verdict) {
  const Ray r = rays.Get(i);
  std::fprintf(stderr,
               "fuzz: %s answer differs from brute force (bvh width %d, kernel %s), ray %zu "
               "o=(%a, %a, %a) d=(%a, %a, %a) [%a, %a]: got prim %u t %a, want prim %u t %a\n",
               query, width, TraceKernelName(kernel), i, r.origin.x, r.origin.y, r.origin.z,
               r.direction.x, r.direction.y, r.direction.z, r.tnear, r.tfar, got.prim[i], got.t[i],
               verdict.closest().prim, verdict.closest().t);
}

}  // namespace

ReferenceScene::ReferenceScene(std::span<const MeshSoA* const> meshes) : meshes_(meshes) {
  for (int width : kWidths) accels_.push_back(Accel::Build(meshes, AccelOptions{width}));
}

void ReferenceScene::Check(const RayBatch& rays) const {
  // The reference judges in double precision and knows where float rounding may decide
  // either way (harness/brute_force.h): within rounding of an edge, of tnear or tfar, where
  // the float test leaves its range, or where t underflows (a ray starting within rounding of
  // a face and moving away). There a hit the box tests cull, and the next hit behind it,
  // are both right (fuzz/regressions/ray_files/denormal_distance_*, underflow_*,
  // rounding_hit_*, unresolved_edge_*).
  std::vector<RayVerdict> verdicts;
  verdicts.reserve(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) verdicts.push_back(BruteForceJudge(meshes_, rays.Get(i)));
  for (size_t w = 0; w < accels_.size(); ++w) {
    for (const KernelRun& run : kKernels) {
      const TraceKernel kernel = run.kernel;
      TraceOptions options;
      options.coherent_run = run.coherent_run;
      HitBatch hits;
      std::vector<uint8_t> occluded;
      accels_[w].Intersect(rays, &hits, kernel, options);
      accels_[w].Occluded(rays, &occluded, kernel, options);
      LANES_CHECK(hits.size() == rays.size() && occluded.size() == rays.size());
      for (size_t i = 0; i < rays.size(); ++i) {
        const TriangleHit got{hits.t[i], hits.u[i], hits.v[i], hits.prim[i]};
        if (!verdicts[i].AcceptsClosest(got)) {
          Report("closest-hit", kWidths[w], kernel, rays, i, hits, verdicts[i]);
          LANES_CHECK(!"closest hit matches brute force");
        }
        if (!verdicts[i].AcceptsOccluded(occluded[i] != 0)) {
          Report("any-hit", kWidths[w], kernel, rays, i, hits, verdicts[i]);
          LANES_CHECK(!"any-hit matches brute force");
        }
      }
      if (kWidths[w] == 2) break;  // the binary tree has one scalar traversal whatever the kernel
    }
  }
}

void CheckAgainstBruteForce(std::span<const MeshSoA* const> meshes, const RayBatch& rays) {
  ReferenceScene(meshes).Check(rays);
}

}  // namespace lanes::fuzz
