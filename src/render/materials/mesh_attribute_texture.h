#pragma once
// Mitsuba 3's mesh_attribute texture (src/textures/mesh_attribute.cpp): a per-vertex value
// interpolated with the hit's barycentrics, or a per-face value, times a scale.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/vec.h"
#include "geometry/mesh_soa.h"
#include "render/materials/texture_point.h"

namespace lanes {

/// One mesh's attributes and triangle corners, copied for (and shared by) the textures that
/// read them, so that they outlive any move of the mesh itself.
struct MeshAttributeData {
  std::string mesh;                       ///< the mesh's name (its file), for messages
  std::vector<MeshAttribute> attributes;  ///< MeshSoA::attributes
  std::vector<uint32_t> corners;          ///< i0, i1, i2 of each triangle

  /// A copy of mesh's attributes and corners.
  static std::shared_ptr<const MeshAttributeData> Of(const MeshSoA& mesh);
};

class MeshAttributeTexture {
 public:
  /// Reads data->attributes[attribute], which must have 1 or 3 channels.
  MeshAttributeTexture(std::shared_ptr<const MeshAttributeData> data, uint32_t attribute, float scale);

  /// At a hit on triangle at.triangle: a face attribute's value, or the vertex attribute
  /// interpolated, (1 - b1 - b2) a0 + b1 a1 + b2 a2; a 1-channel one as grey; times scale.
  /// A triangle index past the mesh gives 0.
  Vec3 Eval(const TexturePoint& at) const;
  /// A 1-channel attribute's value (times scale); for 3 channels, the luminance (Rec. 709).
  float EvalFloat(const TexturePoint& at) const;
  /// The mean over the mesh's vertices or faces, times scale.
  Vec3 Average() const { return average_; }

 private:
  std::shared_ptr<const MeshAttributeData> data_;
  const MeshAttribute* attribute_;
  float scale_;
  Vec3 average_;
};

}  // namespace lanes
