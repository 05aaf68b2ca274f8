#include "fuzz/reference_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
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

/// What double precision can say about whether `ray` meets a triangle.
enum class ExactAnswer { kHit, kMiss, kUnsure };

/// Whether `ray` meets global triangle `prim` within [tnear, tfar], by a double-precision
/// Moller-Trumbore test of the same float inputs. Products of floats are exact in double, but
/// a difference such as 1 - 2^-142 is not, so each of the test's quantities carries an error
/// bound; where one of them is within its bound of its threshold (the ray meets the triangle
/// within rounding of an edge, or of tnear or tfar), the answer is kUnsure. A ray in the
/// triangle's plane counts as missing it.
ExactAnswer HitInDouble(std::span<const MeshSoA* const> meshes, uint32_t prim, const Ray& ray) {
  for (const MeshSoA* m : meshes) {
    if (prim >= m->TriangleCount()) {
      prim -= uint32_t(m->TriangleCount());
      continue;
    }
    const Vec3 a = m->Position(m->i0[prim]), b = m->Position(m->i1[prim]), c = m->Position(m->i2[prim]);
    const double e1[3] = {double(b.x) - a.x, double(b.y) - a.y, double(b.z) - a.z};
    const double e2[3] = {double(c.x) - a.x, double(c.y) - a.y, double(c.z) - a.z};
    const double d[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
    const double o[3] = {double(ray.origin.x) - a.x, double(ray.origin.y) - a.y, double(ray.origin.z) - a.z};
    auto cross = [](const double* x, const double* y, double* out) {
      out[0] = x[1] * y[2] - x[2] * y[1], out[1] = x[2] * y[0] - x[0] * y[2], out[2] = x[0] * y[1] - x[1] * y[0];
    };
    auto dot = [](const double* x, const double* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
    auto norm = [](const double* x) { return std::fabs(x[0]) + std::fabs(x[1]) + std::fabs(x[2]); };
    double p[3], q[3];
    cross(d, e2, p);
    const double det = dot(e1, p);
    if (det == 0 || !std::isfinite(det)) return ExactAnswer::kMiss;
    cross(o, e1, q);
    // Scaled by det, so that only sums of triple products remain to bound: u = u_det / det.
    double u_det = dot(o, p), v_det = dot(d, q), t_det = dot(e2, q);
    if (det < 0) u_det = -u_det, v_det = -v_det, t_det = -t_det;
    const double abs_det = std::fabs(det);
    // Every triple product here is bounded by the product of its factors' 1-norms, and
    // computed (from rounded differences) within a few units of 2^-53 of that bound; 2^-40
    // leaves a wide margin.
    constexpr double kRelativeError = 0x1.0p-40;
    const double uv_error = kRelativeError * norm(o) * norm(d) * (norm(e1) + norm(e2));
    const double det_error = kRelativeError * norm(e1) * norm(d) * norm(e2);
    const double t_error = kRelativeError * norm(e2) * norm(o) * norm(e1);
    const double w_det = abs_det - u_det - v_det;
    // t = t_det / det against a finite bound: t_det against bound * det, whose error is the
    // bound times det's.
    auto near_bound = [&](float bound) {
      if (!std::isfinite(bound)) return false;
      return std::fabs(t_det - double(bound) * abs_det) <= t_error + std::fabs(double(bound)) * det_error;
    };
    if (std::fabs(u_det) <= uv_error || std::fabs(v_det) <= uv_error ||
        std::fabs(w_det) <= 2 * uv_error + det_error || near_bound(ray.tnear) || near_bound(ray.tfar))
      return ExactAnswer::kUnsure;
    const bool hit = u_det >= 0 && v_det >= 0 && w_det >= 0 && t_det >= double(ray.tnear) * abs_det &&
                     t_det <= double(ray.tfar) * abs_det;
    return hit ? ExactAnswer::kHit : ExactAnswer::kMiss;
  }
  return ExactAnswer::kMiss;
}

/// One closest-hit answer.
struct Hit {
  float t, u, v;
  uint32_t prim;
};
Hit HitOf(const HitBatch& hits, size_t i) { return {hits.t[i], hits.u[i], hits.v[i], hits.prim[i]}; }

/// A known limit, not a lost hit: a hit brute force reports that the exact geometry does not
/// have, or may not have (double precision cannot tell). The watertight test rounds to the
/// coordinates' precision (and where t is below the smallest normal float its products
/// underflow), so a ray starting within rounding of a face and moving away can "hit" it at
/// t ~ 0, and a ray passing a hair outside an edge can hit at that edge. The box tests -
/// node boxes, and for packets leaf-triangle boxes - are exact there and may cull such a
/// triangle, and the BVH then answers with the next hit, which is the true one. (fuzz/regressions/ray_files/denormal_distance_*, underflow_*,
/// rounding_hit_*, unresolved_edge_*.)
bool ArtefactHit(std::span<const MeshSoA* const> meshes, const Hit& hit, const Ray& ray) {
  if (hit.prim == kInvalidPrim) return false;
  if (std::fabs(hit.t) < std::numeric_limits<float>::min()) return true;
  return HitInDouble(meshes, hit.prim, ray) != ExactAnswer::kHit;
}

/// For a ray whose closest hit is an artefact: the hits brute force finds after it, in
/// order, up to and including the first that is not one (or a miss). The BVH may skip any
/// run of artefacts, so each of these is an acceptable closest hit.
struct ArtefactChain {
  std::vector<Hit> next;
  bool ends_in_miss = false;  ///< every hit of the ray is an artefact
};

ArtefactChain ChainAfter(std::span<const MeshSoA* const> meshes, Ray ray, Hit hit) {
  ArtefactChain chain;
  RayBatch one;
  one.Resize(1);
  HitBatch found;
  // A few artefacts in a row at most (faces meeting near the origin).
  for (int round = 0; round < 8; ++round) {
    ray.tnear = std::nextafter(hit.t, std::numeric_limits<float>::infinity());
    one.Set(0, ray);
    BruteForceIntersect(meshes, one, &found);
    hit = HitOf(found, 0);
    if (hit.prim == kInvalidPrim) {
      chain.ends_in_miss = true;
      break;
    }
    chain.next.push_back(hit);
    if (!ArtefactHit(meshes, hit, ray)) break;
  }
  return chain;
}

bool SameHit(const Hit& got, const Hit& want) {
  if (got.prim == want.prim) {
    if (want.prim == kInvalidPrim) return std::isinf(got.t) && got.t > 0;
    return got.t == want.t && got.u == want.u && got.v == want.v;
  }
  return got.prim != kInvalidPrim && want.prim != kInvalidPrim && std::fabs(got.t - want.t) <= 1e-6f * std::fabs(want.t);
}

/// The closest hit matches brute force's, or - where that is an artefact - one of the hits
/// after it that the BVH may have reached by skipping artefacts (a miss if all are).
bool SameClosest(const Hit& got, const Hit& want, const ArtefactChain* chain) {
  if (SameHit(got, want)) return true;
  if (chain == nullptr) return false;
  if (got.prim == kInvalidPrim) return chain->ends_in_miss;
  return std::any_of(chain->next.begin(), chain->next.end(), [&](const Hit& h) { return SameHit(got, h); });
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
  std::vector<std::optional<ArtefactChain>> chains(rays.size());
  for (size_t i = 0; i < rays.size(); ++i)
    if (ArtefactHit(meshes_, HitOf(want_hits, i), rays.Get(i)))
      chains[i] = ChainAfter(meshes_, rays.Get(i), HitOf(want_hits, i));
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
        const ArtefactChain* chain = chains[i] ? &*chains[i] : nullptr;
        if (!SameClosest(HitOf(hits, i), HitOf(want_hits, i), chain)) {
          Report("closest-hit", kWidths[w], kernel, rays, i, hits, want_hits);
          LANES_CHECK(!"closest hit matches brute force");
        }
        // Where every hit of the ray is an artefact, "not occluded" is right too.
        if (occluded[i] != want_occluded[i] && !(chain && !occluded[i] && chain->ends_in_miss)) {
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
