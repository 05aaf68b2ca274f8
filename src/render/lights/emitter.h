#pragma once
// Light sources and the scene's set of them. Emitter sampling, the density of a BSDF-sampled
// direction under emitter sampling (for MIS), and photon emission all go through LightSet, so
// integrators never look at a particular emitter type.
//
// Types (Nori's, plus envmap):
//  - area        inside a <mesh>: `radiance` (required); emits from the side its shading normal
//                faces (interpolated vertex normals when the mesh has them, else
//                cross(p1 − p0, p2 − p0)); sampled uniformly by area.
//  - point       `position`, `power` (both required, as in Nori; power is radiant flux, so
//                intensity = power / 4π).
//  - distantdisk `radiance`, `thetaA` (both required; degrees in (0, 180]), `toWorld`
//                (identity): radiance arriving from every direction within thetaA of the
//                toWorld z axis, i.e. seen by rays travelling within thetaA of it (180 =
//                constant environment).
//  - envmap      lanes' extension: `filename` (a lat-long EXR or sRGB PNG, relative to the
//                scene file; required), `scale` (1), `toWorld` (identity); the lat-long
//                convention is Mitsuba's, see lat_long.h (+y up, image centre along +z). Pixels are
//                nearest-looked-up constant patches, importance-sampled by luminance·sin θ.
//                Negative pixels read as 0 (with a warning); non-finite ones are an error.
// Mitsuba 3's emitters (the Mitsuba assembler makes these; Nori's dialect has no name for them):
//  - area        `radiance` may be a texture (EmitterDesc::texture), looked up at the point's uv
//                (Mitsuba still samples the surface uniformly by area, and so does lanes).
//  - spot        `intensity` I (W/sr) along the local +z axis from to_world's origin, full out
//                to beam_width, falling linearly in angle to 0 at cutoff_angle (degrees), times
//                an optional projected texture (spot_light.h).
//  - directional `irradiance` E arriving along the unit direction `direction` (the way the
//                light travels): a delta direction at infinity (directional_light.h).
//  - envmap      Mitsuba's: the image bilinearly interpolated and sampled by the bilinear
//                density of luminance · sin θ (mitsuba_env_map_light.h).
// toWorld of distantdisk and envmap must be a rotation (scale, shear, mirror and projection
// are errors); a translation is accepted and ignored, since these lights are at infinity.
// Radiance, power and scale must be finite and >= 0.
// Selection: one emitter is chosen uniformly (as Nori does, and Mitsuba 3's Scene::
// sample_emitter too), so every pdf includes 1/N.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/bbox.h"
#include "core/error.h"
#include "core/transform.h"
#include "core/vec.h"
#include "geometry/analytic_shape.h"
#include "io/image_io.h"
#include "render/materials/texture.h"

namespace lanes {

struct MeshSoA;
struct SceneNode;

enum class EmitterType : uint8_t {
  kArea,
  kPoint,
  kDistantDisk,
  kEnvMap,         ///< lanes' (Nori-dialect) envmap: nearest pixels
  kSpot,           ///< Mitsuba's spot
  kDirectional,    ///< Mitsuba's directional
  kMitsubaEnvMap,  ///< Mitsuba's envmap: bilinear pixels and density
};

/// An emitter as the scene file describes it.
struct EmitterDesc {
  EmitterType type = EmitterType::kPoint;
  Vec3 radiance{0.0f};    ///< area, distantdisk; spot: intensity; directional: irradiance
  /// area: a textured radiance, which replaces `radiance` when set; spot: the projected texture.
  std::shared_ptr<const Texture> texture;
  float cutoff_angle = 20.0f;  ///< spot, degrees
  float beam_width = 15.0f;    ///< spot, degrees
  Vec3 direction{0.0f, 0.0f, 1.0f};  ///< directional: unit, the way the light travels
  bool mis_compensation = false;     ///< Mitsuba envmap
  Vec3 position{0.0f};    ///< point
  Vec3 power{0.0f};       ///< point
  float theta_a = 180.0f; ///< distantdisk, degrees
  Transform to_world;     ///< distantdisk, envmap, spot
  std::shared_ptr<const RgbImage> image;  ///< envmap
  float scale = 1.0f;     ///< envmap
  uint32_t mesh = 0;      ///< area: the mesh it belongs to (set by the scene loader)
  /// area: the analytic shape it belongs to instead (an index into the scene's shapes), or
  /// -1. Kept apart from `mesh` so that it stays right however many meshes are added later.
  int32_t shape = -1;
  SourceLocation location;  ///< the <emitter> element, for errors LightSet::Build reports
};

/// Reads an <emitter> node (any type; the loader decides where each may appear). Relative
/// file names resolve against the node's base directory. Throws Error at the offending
/// location for a missing or invalid property (negative radiance, thetaA outside (0, 180]...).
EmitterDesc LoadEmitter(const SceneNode& node);

/// An emitter sample seen from a reference point.
struct LightSample {
  Vec3 wi;                 ///< unit direction from the reference point toward the light
  float distance = 0.0f;   ///< to the sampled light point; +inf for environment lights
  Vec3 value{0.0f};        ///< emitted radiance / pdf (delta lights: intensity / distance²)
  float pdf = 0.0f;        ///< solid-angle density including selection; 0 for delta lights
  bool delta = false;
};

/// A photon leaving a light: its ray and the flux it carries (already divided by every pdf).
struct PhotonSample {
  Vec3 origin, direction;
  Vec3 power{0.0f};
};

class LightSet {
 public:
  LightSet();
  ~LightSet();
  LightSet(LightSet&&) noexcept;
  LightSet& operator=(LightSet&&) noexcept;

  /// Prepares sampling for the emitters. Area emitters copy their mesh's triangles, so the
  /// set does not keep references into meshes. scene_bounds sizes the disk photons leave from
  /// for environment lights. Throws Error for an area emitter on a mesh of zero area.
  /// An area emitter names its mesh (`mesh`), or its analytic shape (`shape`), whose object
  /// index (for IsEmissive, AreaRadiance, AreaPdf) is then meshes.size() + shape.
  static LightSet Build(std::vector<EmitterDesc> emitters, const std::vector<MeshSoA>& meshes,
                        const BBox& scene_bounds, std::span<const AnalyticShape> shapes = {});

  size_t size() const;
  bool empty() const { return size() == 0; }
  /// True if some emitter is seen by rays that escape the scene (distantdisk, envmap).
  bool HasEnvironment() const;

  /// Samples an emitter and a point or direction on it, seen from ref_p. u_select picks the
  /// emitter; u picks the point. A sample with zero value (back side, outside the cone) is valid.
  LightSample Sample(Vec3 ref_p, float u_select, Vec2 u) const;

  /// True if mesh has an area emitter.
  bool IsEmissive(uint32_t mesh) const;
  /// Radiance leaving an emissive mesh's point with shading normal n toward direction
  /// to_viewer (zero on the back side, and for meshes that do not emit); a textured radiance
  /// is looked up at `at` (the hit's SurfacePoint::TextureAt()).
  Vec3 AreaRadiance(uint32_t mesh, Vec3 n, Vec3 to_viewer, const TexturePoint& at = TexturePoint()) const;
  /// Solid-angle density, selection included, with which Sample(ref_p, ...) would produce the
  /// point p_light (shading normal n_light) of emissive mesh `mesh`.
  float AreaPdf(uint32_t mesh, Vec3 ref_p, Vec3 p_light, Vec3 n_light) const;

  /// Radiance arriving along a ray that leaves the scene in unit direction d (sum over the
  /// environment emitters), and the density, selection included, of sampling d by Sample.
  Vec3 Background(Vec3 d) const;
  float BackgroundPdf(Vec3 d) const;

  /// A photon from the emitters (uniform selection), from five uniform numbers.
  PhotonSample SamplePhoton(float u_select, Vec2 u_position, Vec2 u_direction) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lanes
