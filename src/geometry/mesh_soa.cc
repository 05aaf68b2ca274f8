#include "geometry/mesh_soa.h"

namespace lanes {

BBox MeshSoA::Bounds() const {
  BBox b;
  for (size_t i = 0; i < px.size(); ++i) b.Extend(Position(uint32_t(i)));
  return b;
}

}  // namespace lanes
