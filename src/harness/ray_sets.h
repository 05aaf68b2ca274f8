#pragma once
// The three ray sets the trace benchmarks measure, made the same way for any mesh: primary
// rays from a camera that frames it, shadow rays from their hits towards a point light, and
// cosine-weighted diffuse bounce rays from the same hits (after tinybvh's speed test, which
// times these three coherence levels). Every set has one record per pixel; where the primary
// ray missed, the shadow and diffuse records are invalid (tnear = 1 > tfar = 0), so record i
// is always pixel i.

#include <cstdint>

#include "accel/accel.h"
#include "core/ray_batch.h"
#include "core/bbox.h"
#include "geometry/mesh_soa.h"
#include "io/ray_file.h"
#include "render/camera/camera.h"

namespace lanes {

/// Where the rays of a mesh's sets come from.
struct RaySetup {
  PerspectiveCamera camera;
  Vec3 light;                ///< point light for the shadow rays, outside the bounds
  float scene_scale = 1.0f;  ///< bounding-box diagonal, for offsetting secondary origins
  uint64_t seed = 1;         ///< diffuse directions: PCG32 seeded per pixel from this
};

/// A camera looking at the centre of the mesh's bounds from the front, slightly above and to
/// the right (the view of the Nori dragon scene), 40 degree horizontal field of view, just far
/// enough that every vertex is in frame; the light sits above and beside the mesh, three
/// bounding radii from the centre.
RaySetup MakeRaySetup(const MeshSoA& mesh, int width, int height, uint64_t seed = 1);

/// One ray through each pixel centre, row-major from the top row (Nori's camera convention).
RayBatch MakePrimaryRays(const PerspectiveCamera& camera);

/// From each primary hit (offset off the surface on the side the primary ray came from)
/// towards the light, tnear = 0, tfar = the distance to the light. `hits` are the primary
/// rays' closest hits on `mesh` (prim = triangle index in the mesh).
RayBatch MakeShadowRays(const MeshSoA& mesh, const RayBatch& primary, const HitBatch& hits,
                        const RaySetup& setup);
/// From each primary hit, a cosine-weighted direction about the geometric normal turned to
/// face the camera, unbounded; pixel i draws from SampleRng(seed, i, 0), so the set does not
/// depend on the thread count.
RayBatch MakeDiffuseRays(const MeshSoA& mesh, const RayBatch& primary, const HitBatch& hits,
                         const RaySetup& setup);

/// All three sets of a mesh, the primary ones traced through `accel` (built over that mesh
/// alone) to find the hits the others start from.
struct RaySets {
  RaySetup setup;
  RayBatch primary, shadow, diffuse;

  const RayBatch& Get(RayKind kind) const {
    return kind == RayKind::kPrimary ? primary : kind == RayKind::kShadow ? shadow : diffuse;
  }
};
RaySets MakeRaySets(const MeshSoA& mesh, const Accel& accel, int width, int height,
                    uint64_t seed = 1);

/// Closest hits of a large set, traced as batches of `batch_size` rays in parallel (oneTBB),
/// since Accel's own calls are serial per batch.
void IntersectInBatches(const Accel& accel, const RayBatch& rays, HitBatch* hits,
                        TraceKernel kernel = TraceKernel::kAuto, size_t batch_size = 4096);
/// Any-hit flags of a large set, the same way.
void OccludedInBatches(const Accel& accel, const RayBatch& rays, std::vector<uint8_t>* occluded,
                       TraceKernel kernel = TraceKernel::kAuto, size_t batch_size = 4096);

/// Whether record i of a batch is a ray to trace (the files' and the facade's rule).
inline bool IsValidRay(const RayBatch& rays, size_t i) { return rays.tfar[i] >= rays.tnear[i]; }
/// How many records are valid rays.
size_t CountValidRays(const RayBatch& rays);

}  // namespace lanes
