#include "render/materials/mesh_attribute_texture.h"

#include "core/error.h"

namespace lanes {

std::shared_ptr<const MeshAttributeData> MeshAttributeData::Of(const MeshSoA& mesh) {
  auto data = std::make_shared<MeshAttributeData>();
  data->mesh = mesh.name;
  data->attributes = mesh.attributes;
  data->corners.resize(3 * mesh.TriangleCount());
  for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
    data->corners[3 * t] = mesh.i0[t];
    data->corners[3 * t + 1] = mesh.i1[t];
    data->corners[3 * t + 2] = mesh.i2[t];
  }
  return data;
}

MeshAttributeTexture::MeshAttributeTexture(std::shared_ptr<const MeshAttributeData> data, uint32_t attribute,
                                           float scale)
    : data_(std::move(data)), attribute_(&data_->attributes.at(attribute)), scale_(scale) {
  const uint32_t c = attribute_->channels;
  LANES_CHECK(c == 1 || c == 3);
  double sum[3] = {0, 0, 0};
  const size_t elements = attribute_->values.size() / c;
  for (size_t e = 0; e < elements; ++e)
    for (uint32_t k = 0; k < 3; ++k) sum[k] += attribute_->values[e * c + (c == 1 ? 0 : k)];
  const double n = elements ? double(elements) : 1.0;
  average_ = Vec3(float(sum[0] / n), float(sum[1] / n), float(sum[2] / n)) * scale_;
}

Vec3 MeshAttributeTexture::Eval(const TexturePoint& at) const {
  const MeshAttribute& a = *attribute_;
  const size_t c = a.channels, t = at.triangle;
  if (3 * t + 2 >= data_->corners.size()) return Vec3(0.0f);
  auto value = [&](size_t element) {
    const float* v = &a.values[element * c];
    return c == 1 ? Vec3(v[0]) : Vec3(v[0], v[1], v[2]);
  };
  if (a.per_face) return value(t) * scale_;
  const uint32_t* corner = &data_->corners[3 * t];
  const float b1 = at.bary.x, b2 = at.bary.y, b0 = 1.0f - b1 - b2;
  return (value(corner[0]) * b0 + value(corner[1]) * b1 + value(corner[2]) * b2) * scale_;
}

float MeshAttributeTexture::EvalFloat(const TexturePoint& at) const {
  const Vec3 v = Eval(at);
  if (attribute_->channels == 1) return v.x;
  return Luminance(v);
}

}  // namespace lanes
