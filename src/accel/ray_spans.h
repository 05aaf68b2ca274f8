#pragma once
// A RayBatch as the SIMD kernels (simd/traverse.h) take it: pointers into its arrays.

#include <cstddef>

#include "core/ray_batch.h"
#include "simd/traverse.h"

namespace lanes {

/// Rays [begin, end) of `rays`; valid while `rays` is neither resized nor destroyed.
inline RaySpans SpansOf(const RayBatch& rays, size_t begin, size_t end) {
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

/// All of `rays`.
inline RaySpans SpansOf(const RayBatch& rays) { return SpansOf(rays, 0, rays.size()); }

}  // namespace lanes
