#include "accel/leaf_triangles.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>

#include "core/error.h"

namespace lanes {

void LeafTriangles::Resize(size_t n) {
  for (auto* a : {&v0x, &v0y, &v0z, &v1x, &v1y, &v1z, &v2x, &v2y, &v2z}) a->resize(n);
  prim.resize(n);
}

std::vector<uint32_t> MeshTriangleOffsets(std::span<const MeshSoA* const> meshes) {
  std::vector<uint32_t> offsets(meshes.size() + 1, 0);
  uint64_t total = 0;
  for (size_t k = 0; k < meshes.size(); ++k) {
    offsets[k] = uint32_t(total);
    total += meshes[k]->TriangleCount();
    // Global indices are uint32_t and kInvalidPrim must stay free.
    LANES_CHECK(total < 0xFFFFFFFFull);
  }
  offsets[meshes.size()] = uint32_t(total);
  return offsets;
}

LeafTriangles PackLeafTriangles(std::span<const MeshSoA* const> meshes,
                                std::span<const uint32_t> offsets,
                                std::span<const uint32_t> leaf_order) {
  LANES_CHECK(offsets.size() == meshes.size() + 1);
  LeafTriangles tris;
  tris.Resize(leaf_order.size());
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, leaf_order.size(), 8 * 1024),
      [&](const tbb::blocked_range<size_t>& r) {
        for (size_t j = r.begin(); j < r.end(); ++j) {
          const uint32_t global = leaf_order[j];
          // The mesh whose range holds `global`: the last offset <= global. Empty meshes
          // share their offset with the next one, and upper_bound skips past them.
          const size_t k =
              size_t(std::upper_bound(offsets.begin(), offsets.end(), global) - offsets.begin()) -
              1;
          const MeshSoA& mesh = *meshes[k];
          const uint32_t local = global - offsets[k];
          const uint32_t a = mesh.i0[local], b = mesh.i1[local], c = mesh.i2[local];
          tris.v0x[j] = mesh.px[a];
          tris.v0y[j] = mesh.py[a];
          tris.v0z[j] = mesh.pz[a];
          tris.v1x[j] = mesh.px[b];
          tris.v1y[j] = mesh.py[b];
          tris.v1z[j] = mesh.pz[b];
          tris.v2x[j] = mesh.px[c];
          tris.v2y[j] = mesh.py[c];
          tris.v2z[j] = mesh.pz[c];
          tris.prim[j] = global;
        }
      });
  return tris;
}

}  // namespace lanes
