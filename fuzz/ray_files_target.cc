// FuzzRayFiles: the .rays and .hits readers, and the kernels on whatever rays they let in.

#include <memory>
#include <vector>

#include "core/error.h"
#include "fuzz/fuzz_targets.h"
#include "fuzz/reference_check.h"
#include "io/ray_file.h"

namespace lanes::fuzz {
namespace {

// Brute force costs rays x triangles; a few hundred rays keep one input well under a second.
constexpr size_t kMaxTracedRays = 256;

/// A small fixed scene with shared edges, an axis-aligned face, a sliver and a far, huge
/// triangle, so that arbitrary rays meet the cases the kernels must agree on.
std::vector<MeshSoA> MakeMeshes() {
  MeshSoA m;
  auto vertex = [&m](float x, float y, float z) {
    m.px.push_back(x), m.py.push_back(y), m.pz.push_back(z);
    return uint32_t(m.px.size() - 1);
  };
  auto triangle = [&m](uint32_t a, uint32_t b, uint32_t c) {
    m.i0.push_back(a), m.i1.push_back(b), m.i2.push_back(c);
  };
  // A unit tetrahedron: closed, its faces share edges.
  const uint32_t o = vertex(0, 0, 0), x = vertex(1, 0, 0), y = vertex(0, 1, 0), z = vertex(0, 0, 1);
  triangle(o, y, x), triangle(o, x, z), triangle(o, z, y), triangle(x, y, z);
  // A 4 x 4 grid of unit quads at z = -1.
  uint32_t grid[5][5];
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 4; ++i) grid[j][i] = vertex(float(i) - 2, float(j) - 2, -1);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      triangle(grid[j][i], grid[j][i + 1], grid[j + 1][i + 1]), triangle(grid[j][i], grid[j + 1][i + 1], grid[j + 1][i]);
  // A sliver and a huge far triangle.
  triangle(vertex(-1, 2, 0), vertex(1, 2, 0), vertex(0, 2, 1e-6f));
  triangle(vertex(-1e30f, -1e30f, 1e20f), vertex(1e30f, -1e30f, 1e20f), vertex(0, 1e30f, 1e20f));
  return {std::move(m)};
}

const ReferenceScene& Scene() {
  static const std::vector<MeshSoA> meshes = MakeMeshes();
  static const std::vector<const MeshSoA*> pointers = {&meshes[0]};
  static const ReferenceScene scene(pointers);
  return scene;
}

}  // namespace

void FuzzRayFiles(std::span<const uint8_t> data) {
  try {
    const HitFile hits = ParseHitFile(data, "fuzz.hits");
    LANES_CHECK(hits.t.size() == hits.prim.size());
  } catch (const Error&) {
  }
  RayFile file;
  try {
    file = ParseRayFile(data, "fuzz.rays");
  } catch (const Error&) {
    return;
  }
  LANES_CHECK(file.width == 0 ? file.height == 0 || file.rays.size() == 0
                              : uint64_t(file.width) * file.height == file.rays.size());
  if (file.rays.size() > kMaxTracedRays) return;
  Scene().Check(file.rays);
}

}  // namespace lanes::fuzz
