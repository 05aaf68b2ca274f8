#include "geometry/mesh_edits.h"

#include <utility>

namespace lanes {

void FlipNormals(MeshSoA* mesh) {
  std::swap(mesh->i1, mesh->i2);
  for (HugePageVector<float>* n : {&mesh->nx, &mesh->ny, &mesh->nz})
    for (float& c : *n) c = -c;
}

void DropVertexNormals(MeshSoA* mesh) {
  mesh->nx.clear();
  mesh->ny.clear();
  mesh->nz.clear();
  mesh->nx.shrink_to_fit();
  mesh->ny.shrink_to_fit();
  mesh->nz.shrink_to_fit();
}

void FlipTextureV(MeshSoA* mesh) {
  for (float& v : mesh->v) v = 1.0f - v;
}

}  // namespace lanes
