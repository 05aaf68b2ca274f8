// Kernel selection for the Accel facade: wide trees go to the SIMD kernels of simd/traverse.h
// (one dynamic dispatch per batch), the binary tree to the scalar traversal.
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_reduce.h>

#include <vector>

#include "accel/accel.h"
#include "accel/accel_impl.h"
#include "accel/bvh_traversal.h"
#include "accel/ray_order.h"
#include "accel/ray_spans.h"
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

// What kAuto runs: the hybrid kernel, for every kind of ray. It adapts per packet and per
// node, which is what the batches need (a camera tile's rays are coherent, diffuse bounces
// are not, shadow rays are in between): on the dragon's ray sets it was the fastest kernel
// for shadow and diffuse rays and about as fast as 16-ray packets for primary ones, while
// packets fall behind on diffuse rays and single rays on primary ones. No per-batch coherence guess is needed on top, but the
// caller's promise is used: runs of at least 32 rays through one pixel (TraceOptions::
// coherent_run, the renderer's camera rays) go in 32-ray packets, which render such
// batches faster than 16-ray ones.
SimdKernel SimdKernelFor(TraceKernel kernel, const TraceOptions& options) {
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
  return options.coherent_run >= kHybrid32Rays ? SimdKernel::kHybrid32 : SimdKernel::kHybrid;
}

}  // namespace

void Accel::Intersect(const RayBatch& rays, HitBatch* hits, const TraceOptions& options) const {
  Intersect(rays, hits, TraceKernel::kAuto, options);
}

void Accel::Occluded(const RayBatch& rays, std::vector<uint8_t>* occluded, const TraceOptions& options) const {
  Occluded(rays, occluded, TraceKernel::kAuto, options);
}

namespace {

/// A thread's arrays for tracing a batch in coherent order.
struct ReorderScratch {
  std::vector<uint32_t> order;
  RayBatch rays;
  HitBatch hits;
  std::vector<uint8_t> occluded;
};

ReorderScratch& ThreadReorderScratch() {
  thread_local ReorderScratch scratch;
  return scratch;
}

bool Reorders(const TraceOptions& options, size_t n) { return options.reorder && n >= kReorderMinRays; }

}  // namespace

void Accel::Intersect(const RayBatch& rays, HitBatch* hits, TraceKernel kernel,
                      const TraceOptions& options) const {
  const size_t n = rays.size();
  hits->Resize(n);
  const AccelImpl& impl = *impl_;
  if (impl.wide.width != 0 && Reorders(options, n)) {
    ReorderScratch& r = ThreadReorderScratch();
    SortRaysForCoherence(rays, &r.order);
    GatherRays(rays, r.order, &r.rays);
    r.hits.Resize(n);
    TraceClosest(impl.wide.View(), SpansOf(r.rays), SimdKernelFor(kernel, options), options.hybrid_switch_threshold,
                 {r.hits.t.data(), r.hits.u.data(), r.hits.v.data(), r.hits.prim.data()});
    for (size_t j = 0; j < n; ++j) {
      const uint32_t i = r.order[j];
      hits->t[i] = r.hits.t[j];
      hits->u[i] = r.hits.u[j];
      hits->v[i] = r.hits.v[j];
      hits->prim[i] = r.hits.prim[j];
    }
  } else if (impl.wide.width != 0) {
    TraceClosest(impl.wide.View(), SpansOf(rays), SimdKernelFor(kernel, options),
                 options.hybrid_switch_threshold,
                 {hits->t.data(), hits->u.data(), hits->v.data(), hits->prim.data()});
  } else {
    // The binary tree has only the scalar walk, whatever the kernel.
    for (size_t i = 0; i < n; ++i) {
      const TriangleHit h = IntersectClosest(impl.bvh.nodes, impl.tris, rays.Get(i));
      hits->t[i] = h.t;
      hits->u[i] = h.u;
      hits->v[i] = h.v;
      hits->prim[i] = h.prim;
    }
  }
  if (impl.instances) impl.instances->Intersect(rays, hits, kernel, options);
}

void Accel::Occluded(const RayBatch& rays, std::vector<uint8_t>* occluded, TraceKernel kernel,
                     const TraceOptions& options) const {
  occluded->resize(rays.size());
  const AccelImpl& impl = *impl_;
  if (impl.wide.width != 0 && Reorders(options, rays.size())) {
    ReorderScratch& r = ThreadReorderScratch();
    SortRaysForCoherence(rays, &r.order);
    GatherRays(rays, r.order, &r.rays);
    r.occluded.resize(rays.size());
    TraceAny(impl.wide.View(), SpansOf(r.rays), SimdKernelFor(kernel, options), options.hybrid_switch_threshold,
             r.occluded.data());
    for (size_t j = 0; j < rays.size(); ++j) (*occluded)[r.order[j]] = r.occluded[j];
  } else if (impl.wide.width != 0) {
    TraceAny(impl.wide.View(), SpansOf(rays), SimdKernelFor(kernel, options),
             options.hybrid_switch_threshold, occluded->data());
  } else {
    for (size_t i = 0; i < rays.size(); ++i) {
      (*occluded)[i] = IntersectAny(impl.bvh.nodes, impl.tris, rays.Get(i)) ? 1 : 0;
    }
  }
  if (impl.instances) impl.instances->Occluded(rays, occluded, kernel, options);
}

WalkCounts Accel::CountWalks(const RayBatch& rays, bool any_hit) const {
  const WideBvh& wide = impl_->wide;
  if (wide.width == 0) throw Error("traversal counts need a wide BVH (width 4, 8 or 16)");
  const WideBvhView view = wide.View();
  // Integer sums: the same totals whatever the split.
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, rays.size(), 256), WalkCounts{},
      [&](const tbb::blocked_range<size_t>& range, WalkCounts sum) {
        const RaySpans spans = SpansOf(rays, range.begin(), range.end());
        const size_t n = range.size();
        TraceCounts c;
        if (any_hit) {
          std::vector<uint8_t> occluded(n);
          CountAny(view, spans, occluded.data(), &c);
        } else {
          std::vector<float> t(n), u(n), v(n);
          std::vector<uint32_t> prim(n);
          CountClosest(view, spans, {t.data(), u.data(), v.data(), prim.data()}, &c);
        }
        return sum += WalkCounts{c.rays, c.nodes, c.leaves, c.triangles};
      },
      [](WalkCounts a, const WalkCounts& b) { return a += b; });
}

}  // namespace lanes
