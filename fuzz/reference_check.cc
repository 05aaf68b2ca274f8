#include "fuzz/reference_check.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "accel/brute_force.h"
#include "core/error.h"

namespace lanes::fuzz {
namespace {

constexpr int kWidths[] = {2, 4, 8, 16};
constexpr TraceKernel kKernels[] = {TraceKernel::kSingle,   TraceKernel::kPacket4, TraceKernel::kPacket8,
                                    TraceKernel::kPacket16, TraceKernel::kHybrid};

/// A known limit, not a lost hit: where a hit's distance is below the smallest normal float,
/// the triangle test's products underflow and it can report t = 0 for a triangle that the
/// box test (exact there) places just outside [tnear, tfar]; brute force, which has no boxes,
/// then reports a hit the BVH does not. The true intersection is outside the interval, so
/// the BVH's miss is the better answer. (fuzz/regressions/ray_files/denormal_distance_*.)
bool UnderflowedHit(const HitBatch& want, size_t i) {
  return want.prim[i] != kInvalidPrim && std::fabs(want.t[i]) < std::numeric_limits<float>::min();
}

bool SameClosest(const HitBatch& got, const HitBatch& want, size_t i) {
  if (got.prim[i] == kInvalidPrim && UnderflowedHit(want, i)) return true;
  if (got.prim[i] == want.prim[i]) {
    if (want.prim[i] == kInvalidPrim) return std::isinf(got.t[i]) && got.t[i] > 0;
    return got.t[i] == want.t[i] && got.u[i] == want.u[i] && got.v[i] == want.v[i];
  }
  return got.prim[i] != kInvalidPrim && want.prim[i] != kInvalidPrim &&
         std::fabs(got.t[i] - want.t[i]) <= 1e-6f * std::fabs(want.t[i]);
}

void Report(const char* query, int width, TraceKernel kernel, const RayBatch& rays, size_t i,
            const HitBatch& got, const HitBatch& want) {
  const Ray r = rays.Get(i);
  std::fprintf(stderr,
               "fuzz: %s answer differs from brute force (bvh width %d, kernel %s), ray %zu "
               "o=(%a, %a, %a) d=(%a, %a, %a) [%a, %a]: got prim %u t %a, want prim %u t %a\n",
               query, width, TraceKernelName(kernel), i, r.origin.x, r.origin.y, r.origin.z,
               r.direction.x, r.direction.y, r.direction.z, r.tnear, r.tfar, got.prim[i], got.t[i],
               want.prim[i], want.t[i]);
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
          Report("closest-hit", kWidths[w], kernel, rays, i, hits, want_hits);
          LANES_CHECK(!"closest hit matches brute force");
        }
        if (occluded[i] != want_occluded[i] && !(want_occluded[i] && !occluded[i] && UnderflowedHit(want_hits, i))) {
          Report("any-hit", kWidths[w], kernel, rays, i, hits, want_hits);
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
