#pragma once
// A loaded scene: camera, film settings, integrator, meshes and their acceleration structure.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "core/transform.h"
#include "core/rank_group.h"
#include "geometry/analytic_shape.h"
#include "geometry/mesh_soa.h"
#include "render/camera/camera_model.h"
#include "render/camera/film_desc.h"
#include "render/camera/filter.h"
#include "render/integrators/aov.h"
#include "render/materials/bsdf.h"
#include "render/lights/emitter.h"
#include "render/samplers/sampler_desc.h"

namespace lanes {

class Integrator;

/// Where a ray hit a surface, with the normals Nori's integrators use.
struct SurfacePoint {
  Vec3 p;           ///< hit position, from the barycentrics (shapes: from the exact surface)
  Vec3 ng;          ///< unit geometric normal, cross(p1 − p0, p2 − p0) (winding decides its side)
  Vec3 ns;          ///< unit shading normal: interpolated vertex normals, else ng
  Vec2 uv;          ///< interpolated texture coordinates (0 when the mesh has none)
  /// The object hit, which indexes Scene::bsdfs: a mesh (0 .. meshes.size() − 1), analytic
  /// shape k as meshes.size() + k, or object j of instanced group g as
  /// groups[g].first_object + j, the same for every instance of g. (Named for the meshes it
  /// first indexed alone.)
  uint32_t mesh = 0;
  uint32_t triangle = 0;  ///< the triangle's index within its mesh (0 for analytic shapes)
  Vec2 bary{0.0f, 0.0f};  ///< the hit's barycentrics on that triangle (u, v of the trace)
  /// dp/du and dp/dv, Mitsuba 3's si.dp_du and si.dp_dv: a triangle's from its uv deltas, else
  /// (no uv, or a degenerate uv triangle) the axes of Frame(ng); a shape's from its
  /// parameterisation. In lanes' uv, whose v runs opposite to Mitsuba's (so dp/dv is negated
  /// against Mitsuba's, dp/du the same). What the tangent frame follows (ShadingFrame).
  Vec3 dp_du{0.0f}, dp_dv{0.0f};

  /// Where the object's textures are looked up.
  TexturePoint TextureAt() const { return TexturePoint(uv, triangle, bary); }
};

/// A group of objects placed only through instances (Mitsuba 3's shapegroup): meshes and
/// analytic shapes in the group's own space, each with its BSDF, and one tree over them,
/// kept once however many instances place it. Group primitive ids: its triangles
/// (triangle_offsets), then shape k at TriangleCount() + k; group objects: meshes, then shapes.
struct InstanceGroup {
  std::string id;  ///< the scene file's name for it, for messages
  std::vector<MeshSoA> meshes;
  std::vector<AnalyticShape> shapes;
  std::vector<Bsdf> bsdfs;                 ///< the meshes', then the shapes' (AddGroupMesh, AddGroupShape)
  std::vector<uint32_t> triangle_offsets;  ///< first group prim of each mesh, plus the total (BuildAccel)
  uint32_t first_object = 0;  ///< Scene::bsdfs index of the group's object 0 (BuildAccel)

  uint64_t TriangleCount() const { return triangle_offsets.empty() ? 0 : triangle_offsets.back(); }
  uint64_t PrimCount() const { return TriangleCount() + shapes.size(); }
};

/// One placement of a group (Mitsuba 3's instance): the group's geometry seen through
/// to_world, which must be affine and invertible.
struct Instance {
  uint32_t group = 0;  ///< index into Scene::groups
  Transform to_world;
  bool mirrors = false;  ///< to_world's linear part has a negative determinant (AddInstance sets it)
};

/// Everything a render needs. Meshes are in world space; analytic shapes carry their own
/// to_world. Primitive ids (HitBatch::prim): the meshes' triangles first (triangle_offsets),
/// then shape k at TriangleCount() + k, then instance i's group prim p at
/// instance_prims[i] + p.
struct Scene {
  std::string path;  ///< the scene file
  /// A hash of the content of every file the load read (the scene XML, meshes, images),
  /// whatever their order or paths: two processes (or two farm jobs) that loaded the same
  /// bytes agree on it, and a different copy anywhere disagrees. 0 until the loader sets it
  /// (LoadScene, or a caller holding an InputRecorder across the load).
  uint64_t input_hash = 0;
  Camera camera;
  ReconstructionFilter filter = ReconstructionFilter::Gaussian();
  /// What the film outputs: its crop window (the render's, unless RenderOptions::crop is
  /// set) and pixel format. Its width and height must be the camera's.
  FilmDesc film;
  SamplerDesc sampler;  ///< the <sampler>: kind, sampleCount and options
  std::unique_ptr<Integrator> integrator;
  /// Passes the scene itself asks for (Mitsuba's aov integrator), written beside --aov's, and
  /// their names.
  AovRequest aovs;
  AovNames aov_names;
  std::vector<MeshSoA> meshes;
  std::vector<AnalyticShape> shapes;       ///< exact spheres, disks and cylinders
  /// One per object: the meshes', then the shapes' (SurfacePoint::mesh). AddMesh() and
  /// AddAnalyticShape() keep that order whatever order they are called in. BuildAccel()
  /// appends the groups' after them (InstanceGroup::first_object).
  std::vector<Bsdf> bsdfs;
  std::vector<InstanceGroup> groups;       ///< instanced groups (AddInstanceGroup)
  std::vector<Instance> instances;         ///< their placements (AddInstance)
  /// First global prim of each instance, plus the total (BuildAccel).
  std::vector<uint32_t> instance_prims;
  std::vector<EmitterDesc> emitters;       ///< as read; BuildAccel() prepares `lights` from them
  LightSet lights;
  std::vector<uint32_t> triangle_offsets;  ///< first global prim of each mesh, plus the total
  std::optional<Accel> accel;              ///< set by BuildAccel()

  Scene();
  ~Scene();
  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;

  uint64_t TriangleCount() const { return triangle_offsets.empty() ? 0 : triangle_offsets.back(); }
  /// Builds the BVH over all meshes and the light sampling tables (in the current oneTBB arena),
  /// then the integrator's preprocess, shared across `ranks` (a collective under MPI).
  void BuildAccel(const RankGroup& ranks = LoneProcess());
  /// The surface at barycentrics (u, v) of global triangle prim, or for a shape's prim at
  /// the hit parameters (u, v) the kernels stored (AnalyticShape::SurfaceAt).
  SurfacePoint Surface(uint32_t prim, float u, float v) const;
  /// Surface(prim, u, v).ns alone, bit for bit, without the rest (the normals integrator's
  /// whole need).
  Vec3 ShadingNormal(uint32_t prim, float u, float v) const;
  /// A length scale for offsetting secondary rays: the scene's bounding-box diagonal.
  float scale() const { return scale_; }

 private:
  float scale_ = 1.0f;
};

/// Appends `mesh` with its BSDF; returns its mesh (and object) index.
uint32_t AddMesh(Scene* scene, MeshSoA mesh, Bsdf bsdf);
/// Inserts mesh number `mesh_index`'s BSDF into `bsdfs` (one per object: every mesh's, then
/// every shape's) before the shapes' BSDFs; AddMesh and AddGroupMesh share it.
void InsertMeshBsdf(size_t mesh_index, Bsdf bsdf, std::vector<Bsdf>* bsdfs);

/// Appends analytic shape `shape` with its BSDF; returns its index k in scene->shapes (its
/// object index is meshes.size() + k, its primitive id TriangleCount() + k, once all meshes
/// are in). An area emitter on it sets EmitterDesc::shape = k.
uint32_t AddAnalyticShape(Scene* scene, AnalyticShape shape, Bsdf bsdf);

/// How far a secondary ray must start from a surface point p (in a scene of the given size) so
/// that float error in p cannot put it back behind the surface.
float SecondaryRayEpsilon(Vec3 p, float scene_scale);

/// A ray origin moved off the surface along ng, to the side `direction` leaves on, far enough
/// that float error in p cannot put it back behind the surface (relative to |p| and scene scale).
Vec3 OffsetRayOrigin(const SurfacePoint& s, Vec3 direction, float scene_scale);

}  // namespace lanes
