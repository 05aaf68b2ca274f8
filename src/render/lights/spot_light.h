#pragma once
// Mitsuba 3's spot light: radiant intensity I along the local +z axis from the origin of
// to_world, constant out to the beam width and falling linearly in angle to zero at the
// cutoff angle, optionally times a texture projected through the cone (Mitsuba 3's
// documented `spot` plugin: "the intensity linearly ramps up from cutoff_angle to beam_width").

#include <memory>

#include "core/transform.h"
#include "core/vec.h"
#include "render/lights/emitter.h"
#include "render/materials/texture.h"

namespace lanes {

/// A spot light. Its samples toward a point are deltas (no density, value I·falloff / d²).
class SpotLight {
 public:
  /// desc.cutoff_angle in (0, 180], desc.beam_width in [0, cutoff_angle] degrees (LoadSpot
  /// in the Mitsuba assembler checks); desc.to_world invertible.
  explicit SpotLight(const EmitterDesc& desc);

  /// The falloff factor in [0, 1] for a unit direction in the light's frame: 1 within the
  /// beam width, (cutoff − θ) / (cutoff − beam width) between, 0 from the cutoff on.
  float Falloff(Vec3 local) const;
  /// Intensity (W/sr) toward a unit direction of the light's frame, texture and falloff included.
  Vec3 Intensity(Vec3 local) const;
  /// Where the projected texture is looked up for a direction of the light's frame, in
  /// Mitsuba's uv (v = 0 at the image's top row): the cone's cross-section at z = 1 mapped so
  /// that the cutoff circle touches the unit square's edges.
  Vec2 TextureUv(Vec3 local) const;

  /// The direction to the light and the value I(−wi)·falloff / d² (zero at d = 0).
  LightSample Sample(Vec3 ref_p) const;
  /// A photon leaving in a direction uniform in the cutoff cone, carrying I(ω)·falloff / pdf.
  PhotonSample SamplePhoton(Vec2 u_direction) const;

  /// World position: to_world's image of the origin.
  Vec3 position() const { return position_; }

 private:
  Vec3 LocalDirection(Vec3 world) const { return Normalize(to_local_.ApplyVector(world)); }

  Vec3 intensity_;
  std::shared_ptr<const Texture> texture_;
  Transform to_world_, to_local_;
  Vec3 position_;
  float cutoff_ = 0.0f, beam_ = 0.0f;  // radians
  float cos_cutoff_ = 1.0f, cos_beam_ = 1.0f;
  float inv_transition_ = 0.0f;  // 1 / (cutoff − beam width), 0 when they are equal
  float uv_factor_ = 1.0f;       // tan(cutoff)
};

}  // namespace lanes
