#include "fuzz/reference_check.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include "accel/brute_force.h"
#include "core/error.h"

namespace lanes::fuzz {
namespace {

constexpr int kWidths[] = {2, 4, 8, 16};
constexpr TraceKernel kKernels[] = {TraceKernel::kSingle,   TraceKernel::kPacket4, TraceKernel::kPacket8,
                                    TraceKernel::kPacket16, TraceKernel::kHybrid};

bool SameClosest(const HitBatch& got, const HitBatch& want, size_t i) {
  if (got.prim[i] == want.prim[i]) {
    if (want.prim[i] == kInvalidPrim) return std::isinf(got.t[i]) && got.t[i] > 0;
    return got.t[i] == want.t[i] && got.u[i] == want.u[i] && got.v[i] == want.v[i];
  }
  return got.prim[i] != kInvalidPrim && want.prim[i] != kInvalidPrim &&
         std::fabs(got.t[i] - want.t[i]) <= 1e-6f * std::fabs(want.t[i]);
}

void Report(const char* query, int width, TraceKernel kernel, const RayBatch& rays, size_t i) {
  const Ray r = rays.Get(i);
  std::fprintf(stderr,
               "fuzz: %s answer differs from brute force (bvh width %d, kernel %s), ray %zu "
               "o=(%a, %a, %a) d=(%a, %a, %a) [%a, %a]\n",
               query, width, TraceKernelName(kernel), i, r.origin.x, r.origin.y, r.origin.z,
               r.direction.x, r.direction.y, r.direction.z, r.tnear, r.tfar);
}

}  // namespace

ReferenceScene::ReferenceScene(std::span<const MeshSoA* const> meshes) : meshes_(meshes) {
  for (int width : kWidths) accels_.push_back(Accel::Build(meshes, AccelOptions{width}));
}

void ReferenceScene::Check(const RayBatch& rays) const {
  HitBatch want_hits;
  std::vector<uint8_t> want_occluded;
  BruteForceIntersect(meshes_, rays, &want_hits);
  BruteForceOccluded(meshes_, rays, &want_occluded);
  for (size_t w = 0; w < accels_.size(); ++w) {
    for (TraceKernel kernel : kKernels) {
      HitBatch hits;
      std::vector<uint8_t> occluded;
      accels_[w].Intersect(rays, &hits, kernel);
      accels_[w].Occluded(rays, &occluded, kernel);
      LANES_CHECK(hits.size() == rays.size() && occluded.size() == rays.size());
      for (size_t i = 0; i < rays.size(); ++i) {
        if (!SameClosest(hits, want_hits, i)) {
          Report("closest-hit", kWidths[w], kernel, rays, i);
          LANES_CHECK(!"closest hit matches brute force");
        }
        if (occluded[i] != want_occluded[i]) {
          Report("any-hit", kWidths[w], kernel, rays, i);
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
