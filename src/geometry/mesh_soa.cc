#include "geometry/mesh_soa.h"

namespace lanes {

BBox MeshSoA::Bounds() const {
  BBox b;
  for (size_t i = 0; i < px.size(); ++i) b.Extend(Position(uint32_t(i)));
  return b;
}

const MeshAttribute* MeshSoA::FindAttribute(std::string_view attribute) const {
  for (const MeshAttribute& a : attributes)
    if (a.name == attribute) return &a;
  return nullptr;
}

}  // namespace lanes
