#pragma once
// Mitsuba 3's envmap: radiance at infinity from a lat-long image (the orientation of
// lat_long.h), bilinearly interpolated, importance-sampled by the bilinear interpolant of
// luminance · sin θ (Mitsuba 3's documented envmap plugin and its definition of the lookup).
//
// Mitsuba's grid: the image gains a copy of its first column after its last (the map is
// periodic in φ), columns sit at pixel centres, u = (i + ½) / W, and rows at v = j / (H − 1),
// so the first and last rows are the poles themselves. Radiance between grid points is the
// bilinear blend; the sampling density over (u, v) is the bilinear blend of luminance·sin θ_j
// (normalised), so it vanishes at the poles, and dω = 2π² sin θ du dv converts it.

#include <memory>

#include "core/piecewise_bilinear_2d.h"
#include "core/transform.h"
#include "core/vec.h"
#include "io/image_io.h"
#include "render/lights/emitter.h"
#include "render/lights/environment_photon.h"

namespace lanes {

/// A Mitsuba envmap. Densities are for this light alone; LightSet folds in the selection.
class MitsubaEnvMapLight {
 public:
  /// desc.image at least 2 × 3 pixels, finite and non-negative; desc.to_world a rotation
  /// (the loaders check). desc.mis_compensation subtracts the mean luminance from the
  /// sampling weights (Karlík et al., "MIS Compensation", 2019), as Mitsuba's option does.
  explicit MitsubaEnvMapLight(const EmitterDesc& desc);

  /// A direction drawn by the bilinear density: value = L·scale / pdf.
  LightSample Sample(Vec2 u) const;
  /// Radiance (scale included) seen by a ray escaping in unit world direction d.
  Vec3 Radiance(Vec3 d) const;
  /// Solid-angle density of Sample producing d.
  float Pdf(Vec3 d) const;
  /// A photon arriving from a direction drawn as in Sample.
  PhotonSample SamplePhoton(Vec2 u_position, Vec2 u_direction, const SceneSphere& sphere) const;

  /// The interpolated radiance (scale included) at lat-long coordinates (u, v).
  Vec3 RadianceAt(Vec2 uv) const;

 private:
  EnvironmentDirection SampleDirection(Vec2 u) const;
  Vec3 Grid(int col, int row) const;  // col in [0, W]: W is column 0 again

  std::shared_ptr<const RgbImage> image_;
  float scale_ = 1.0f;
  float half_texel_ = 0.0f;  // ½ / W: the grid's columns sit at pixel centres
  Transform to_world_, to_local_;
  PiecewiseBilinear2D distribution_;
};

}  // namespace lanes
