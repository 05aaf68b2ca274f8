// Kernel selection for the Accel facade: wide trees go to the SIMD kernels of simd/traverse.h
// (one dynamic dispatch per batch), the binary tree to the scalar traversal.
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_reduce.h>

#include <vector>

#include "accel/accel.h"
#include "accel/accel_impl.h"
#include "accel/bvh_traversal.h"
#include "core/error.h"
#include "simd/traverse.h"

namespace lanes {

namespace {
constexpr std::pair<TraceKernel, const char*> kKernelNames[] = {
    {TraceKernel::kAuto, "auto"},         {TraceKernel::kSingle, "single"},
    {TraceKernel::kPacket4, "packet4"},   {TraceKernel::kPacket8, "packet8"},
    {TraceKernel::kPacket16, "packet16"}, {TraceKernel::kHybrid, "hybrid"},
};
}  // namespace

bool ParseTraceKernel(const std::string& name, TraceKernel* out) {
  for (const auto& [kernel, n] : kKernelNames)
    if (name == n) {
      *out = kernel;
      return true;
    }
  return false;
}

const char* TraceKernelName(TraceKernel kernel) {
  for (const auto& [k, n] : kKernelNames)
    if (k == kernel) return n;
  return "?";
}

namespace {

/// Rays [begin, end) of `rays`.
RaySpans SpansOf(const RayBatch& rays, size_t begin, size_t end) {
  RaySpans s;
  s.ox = rays.ox.data() + begin;
  s.oy = rays.oy.data() + begin;
  s.oz = rays.oz.data() + begin;
  s.dx = rays.dx.data() + begin;
  s.dy = rays.dy.data() + begin;
  s.dz = rays.dz.data() + begin;
  s.tnear = rays.tnear.data() + begin;
  s.tfar = rays.tfar.data() + begin;
  s.count = end - begin;
  return s;
}

RaySpans SpansOf(const RayBatch& rays) {
  RaySpans s;
  s.ox = rays.ox.data();
  s.oy = rays.oy.data();
  s.oz = rays.oz.data();
  s.dx = rays.dx.data();
  s.dy = rays.dy.data();
  s.dz = rays.dz.data();
  s.tnear = rays.tnear.data();
  s.tfar = rays.tfar.data();
  s.count = rays.size();
  return s;
}

// What kAuto runs: the hybrid kernel, for every kind of ray. It adapts per packet and per
// node, which is what the batches need (a camera tile's rays are coherent, diffuse bounces
// are not, shadow rays are in between): on the dragon's 1024^2 ray sets at 2 threads
// (AVX-512, BVH16) it was the fastest kernel for shadow and diffuse rays and within 1.5% of
// 16-ray packets for primary ones, while packets lost 18% on diffuse rays and single rays
// half the speed on primary ones. No per-batch coherence guess is needed on top, but a
// batch's promise is used: runs of at least 32 rays through one pixel (RayBatch::
// coherent_run, the renderer's camera rays) go in 32-ray packets, which rendered the dragon
// scene 12% faster than 16-ray ones.
SimdKernel SimdKernelFor(TraceKernel kernel, const RayBatch& rays) {
  switch (kernel) {
    case TraceKernel::kSingle:
      return SimdKernel::kSingle;
    case TraceKernel::kPacket4:
      return SimdKernel::kPacket4;
    case TraceKernel::kPacket8:
      return SimdKernel::kPacket8;
    case TraceKernel::kPacket16:
      return SimdKernel::kPacket16;
    case TraceKernel::kHybrid:
      return SimdKernel::kHybrid;
    case TraceKernel::kAuto:
      break;
  }
  return rays.coherent_run >= kHybrid32Rays ? SimdKernel::kHybrid32 : SimdKernel::kHybrid;
}

}  // namespace

void Accel::Intersect(const RayBatch& rays, HitBatch* hits, TraceKernel kernel) const {
  const size_t n = rays.size();
  hits->Resize(n);
  const AccelImpl& impl = *impl_;
  if (impl.wide.width != 0) {
    TraceClosest(impl.wide.View(), SpansOf(rays), SimdKernelFor(kernel, rays),
                 {hits->t.data(), hits->u.data(), hits->v.data(), hits->prim.data()});
    return;
  }
  // The binary tree has only the scalar walk, whatever the kernel.
  for (size_t i = 0; i < n; ++i) {
    const TriangleHit h = IntersectClosest(impl.bvh.nodes, impl.tris, rays.Get(i));
    hits->t[i] = h.t;
    hits->u[i] = h.u;
    hits->v[i] = h.v;
    hits->prim[i] = h.prim;
  }
}

void Accel::Occluded(const RayBatch& rays, std::vector<uint8_t>* occluded,
                     TraceKernel kernel) const {
  const size_t n = rays.size();
  occluded->resize(n);
  const AccelImpl& impl = *impl_;
  if (impl.wide.width != 0) {
    TraceAny(impl.wide.View(), SpansOf(rays), SimdKernelFor(kernel, rays), occluded->data());
    return;
  }
  for (size_t i = 0; i < n; ++i) {
    (*occluded)[i] = IntersectAny(impl.bvh.nodes, impl.tris, rays.Get(i)) ? 1 : 0;
  }
}

WalkCounts Accel::CountWalks(const RayBatch& rays, bool any_hit) const {
  const WideBvh& wide = impl_->wide;
  if (wide.width == 0) throw Error("traversal counts need a wide BVH (width 4, 8 or 16)");
  const WideBvhView view = wide.View();
  // Integer sums: the same totals whatever the split.
  const TraceCounts total = tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, rays.size(), 256), TraceCounts{},
      [&](const tbb::blocked_range<size_t>& range, TraceCounts counts) {
        const RaySpans spans = SpansOf(rays, range.begin(), range.end());
        const size_t n = range.size();
        if (any_hit) {
          std::vector<uint8_t> occluded(n);
          CountAny(view, spans, occluded.data(), &counts);
        } else {
          std::vector<float> t(n), u(n), v(n);
          std::vector<uint32_t> prim(n);
          CountClosest(view, spans, {t.data(), u.data(), v.data(), prim.data()}, &counts);
        }
        return counts;
      },
      [](TraceCounts a, const TraceCounts& b) {
        a.rays += b.rays;
        a.nodes += b.nodes;
        a.leaves += b.leaves;
        a.triangles += b.triangles;
        return a;
      });
  WalkCounts counts;
  counts.rays = total.rays;
  counts.nodes = total.nodes;
  counts.leaves = total.leaves;
  counts.triangles = total.triangles;
  return counts;
}

}  // namespace lanes
