#include "harness/ray_sets.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/frame.h"
#include "core/rng.h"
#include "core/transform.h"
#include "core/warp.h"
#include "render/assembly/scene.h"

namespace lanes {
namespace {

constexpr float kFovDegrees = 40.0f;

/// The record that stands for "no ray" where the primary ray missed.
constexpr Ray kInvalidRay{{0, 0, 0}, {0, 0, 1}, 1.0f, 0.0f};

/// The hit point and geometric normal of a primary hit, as Scene::Surface computes them, so
/// the benchmark rays leave surfaces exactly as the renderer's secondary rays do.
SurfacePoint HitSurface(const MeshSoA& mesh, uint32_t prim, float u, float v) {
  const Vec3 p0 = mesh.Position(mesh.i0[prim]), p1 = mesh.Position(mesh.i1[prim]),
             p2 = mesh.Position(mesh.i2[prim]);
  SurfacePoint s;
  s.p = p0 * (1.0f - u - v) + p1 * u + p2 * v;
  s.ng = Normalize(Cross(p1 - p0, p2 - p0));
  s.ns = s.ng;
  return s;
}

/// Fills out[i] = make(i) for every primary ray that hit, and the invalid record elsewhere.
template <typename Make>
RayBatch FromPrimaryHits(const MeshSoA& mesh, const RayBatch& primary, const HitBatch& hits,
                         Make&& make) {
  LANES_CHECK(hits.size() == primary.size());
  RayBatch out;
  out.Resize(primary.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, primary.size(), 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t i = r.begin(); i < r.end(); ++i) {
                        if (hits.prim[i] == kInvalidPrim) {
                          out.Set(i, kInvalidRay);
                          continue;
                        }
                        LANES_CHECK(hits.prim[i] < mesh.TriangleCount());
                        out.Set(i, make(i, HitSurface(mesh, hits.prim[i], hits.u[i], hits.v[i])));
                      }
                    });
  return out;
}

/// Runs trace(sub_batch, index) over consecutive slices of `rays` in parallel.
template <typename Trace>
void ForEachSlice(const RayBatch& rays, size_t batch_size, Trace&& trace) {
  LANES_CHECK(batch_size > 0);
  const size_t slices = (rays.size() + batch_size - 1) / batch_size;
  tbb::parallel_for(size_t(0), slices, [&](size_t s) {
    const size_t begin = s * batch_size, end = std::min(rays.size(), begin + batch_size);
    RayBatch slice;
    slice.Resize(end - begin);
    for (size_t i = begin; i < end; ++i) slice.Set(i - begin, rays.Get(i));
    trace(slice, begin);
  });
}

}  // namespace

RaySetup MakeRaySetup(const MeshSoA& mesh, int width, int height, uint64_t seed) {
  const BBox bounds = mesh.Bounds();
  LANES_CHECK(width > 0 && height > 0 && !bounds.Empty());
  const Vec3 center = bounds.Center();
  const float radius = std::max(0.5f * Length(bounds.Extent()), 1e-20f);
  const float tan_h = std::tan(0.5f * kFovDegrees * kPi / 180.0f);
  const float tan_v = tan_h * float(height) / float(width);
  // Nori's lookat basis for this view (dir, left = up x dir, new up = dir x left).
  const Vec3 back = Normalize(Vec3(0.32f, 0.27f, 0.91f));
  const Vec3 left = Normalize(Cross(Vec3(0, 1, 0), -back));
  const Vec3 up = Cross(-back, left);
  // The nearest distance at which every vertex projects inside the frame, plus 5%: a tight
  // frame puts most rays on the mesh, as a real shot does, whatever the mesh's shape.
  float distance = tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, mesh.VertexCount(), 16384), 0.0f,
      [&](const tbb::blocked_range<size_t>& r, float d) {
        for (size_t i = r.begin(); i < r.end(); ++i) {
          const Vec3 o = mesh.Position(uint32_t(i)) - center;
          const float toward = Dot(o, back);
          d = std::max({d, toward + std::fabs(Dot(o, left)) / tan_h, toward + std::fabs(Dot(o, up)) / tan_v});
        }
        return d;
      },
      [](float a, float b) { return std::max(a, b); });
  distance = std::max(distance * 1.05f, 1e-3f * radius);
  const Vec3 origin = center + back * distance;
  Matrix4 look;
  LANES_CHECK(LookAtMatrix(origin, center, Vec3(0, 1, 0), &look));
  Transform to_world;
  LANES_CHECK(Transform::FromMatrix(look, &to_world));
  RaySetup setup;
  setup.camera = PerspectiveCamera(width, height, kFovDegrees, 1e-4f * distance, 1e4f * (distance + radius), to_world);
  setup.light = center + Normalize(Vec3(0.5f, 1.0f, 0.4f)) * (3.0f * radius);
  setup.scene_scale = 2.0f * radius;
  setup.seed = seed;
  return setup;
}

RayBatch MakePrimaryRays(const PerspectiveCamera& camera) {
  const size_t w = size_t(camera.width()), h = size_t(camera.height());
  RayBatch rays;
  rays.Resize(w * h);
  tbb::parallel_for(size_t(0), h, [&](size_t y) {
    for (size_t x = 0; x < w; ++x) rays.Set(y * w + x, camera.GenerateRay(Vec2(float(x) + 0.5f, float(y) + 0.5f)));
  });
  return rays;
}

RayBatch MakeShadowRays(const MeshSoA& mesh, const RayBatch& primary, const HitBatch& hits,
                        const RaySetup& setup) {
  return FromPrimaryHits(mesh, primary, hits, [&](size_t i, const SurfacePoint& s) {
    const Vec3 incoming = Vec3(primary.dx[i], primary.dy[i], primary.dz[i]);
    // Offset towards the side the camera sees: a light behind the surface is then blocked by
    // the surface itself, as it is in a renderer.
    const Vec3 origin = OffsetRayOrigin(s, -incoming, setup.scene_scale);
    const Vec3 to_light = setup.light - origin;
    const float distance = Length(to_light);
    return Ray{origin, to_light / distance, 0.0f, distance};
  });
}

RayBatch MakeDiffuseRays(const MeshSoA& mesh, const RayBatch& primary, const HitBatch& hits,
                         const RaySetup& setup) {
  return FromPrimaryHits(mesh, primary, hits, [&](size_t i, const SurfacePoint& s) {
    const Vec3 incoming = Vec3(primary.dx[i], primary.dy[i], primary.dz[i]);
    const Vec3 n = Dot(s.ng, incoming) > 0 ? -s.ng : s.ng;
    Pcg32 rng = SampleRng(setup.seed, i, 0);
    const float u1 = rng.NextFloat(), u2 = rng.NextFloat();
    const Vec3 direction = Normalize(Frame(n).ToWorld(SquareToCosineHemisphere(Vec2(u1, u2))));
    return Ray{OffsetRayOrigin(s, direction, setup.scene_scale), direction, 0.0f,
               std::numeric_limits<float>::infinity()};
  });
}

RaySets MakeRaySets(const MeshSoA& mesh, const Accel& accel, int width, int height, uint64_t seed) {
  RaySets sets;
  sets.setup = MakeRaySetup(mesh, width, height, seed);
  sets.primary = MakePrimaryRays(sets.setup.camera);
  HitBatch hits;
  IntersectInBatches(accel, sets.primary, &hits);
  sets.shadow = MakeShadowRays(mesh, sets.primary, hits, sets.setup);
  sets.diffuse = MakeDiffuseRays(mesh, sets.primary, hits, sets.setup);
  return sets;
}

void IntersectInBatches(const Accel& accel, const RayBatch& rays, HitBatch* hits,
                        TraceKernel kernel, size_t batch_size) {
  hits->Resize(rays.size());
  ForEachSlice(rays, batch_size, [&](const RayBatch& slice, size_t begin) {
    HitBatch h;
    accel.Intersect(slice, &h, kernel);
    std::copy(h.t.begin(), h.t.end(), hits->t.begin() + begin);
    std::copy(h.u.begin(), h.u.end(), hits->u.begin() + begin);
    std::copy(h.v.begin(), h.v.end(), hits->v.begin() + begin);
    std::copy(h.prim.begin(), h.prim.end(), hits->prim.begin() + begin);
  });
}

void OccludedInBatches(const Accel& accel, const RayBatch& rays, std::vector<uint8_t>* occluded,
                       TraceKernel kernel, size_t batch_size) {
  occluded->resize(rays.size());
  ForEachSlice(rays, batch_size, [&](const RayBatch& slice, size_t begin) {
    std::vector<uint8_t> o;
    accel.Occluded(slice, &o, kernel);
    std::copy(o.begin(), o.end(), occluded->begin() + begin);
  });
}

size_t CountValidRays(const RayBatch& rays) {
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, rays.size(), 16384), size_t(0),
      [&](const tbb::blocked_range<size_t>& r, size_t n) {
        for (size_t i = r.begin(); i < r.end(); ++i) n += IsValidRay(rays, i) ? 1 : 0;
        return n;
      },
      [](size_t a, size_t b) { return a + b; });
}

}  // namespace lanes
