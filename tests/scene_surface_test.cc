// Scene::ShadingNormal against Scene::Surface().ns, bit for bit: the normals integrator uses
// the former, every other integrator the latter, and both must agree.

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "render/assembly/scene.h"

namespace lanes {
namespace {

bool SameBits(Vec3 a, Vec3 b) { return std::memcmp(&a, &b, sizeof a) == 0; }

MeshSoA RandomMesh(std::mt19937& gen, int triangles, bool normals) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  MeshSoA m;
  for (int i = 0; i < 3 * triangles; ++i) {
    m.px.push_back(u(gen)), m.py.push_back(u(gen)), m.pz.push_back(u(gen));
    if (normals) m.nx.push_back(u(gen)), m.ny.push_back(u(gen)), m.nz.push_back(u(gen));
  }
  for (int t = 0; t < triangles; ++t)
    m.i0.push_back(3 * t), m.i1.push_back(3 * t + 1), m.i2.push_back(3 * t + 2);
  if (normals) {  // opposite vertex normals: the interpolated normal can vanish, then ng is used
    m.nx[1] = -m.nx[0], m.ny[1] = -m.ny[0], m.nz[1] = -m.nz[0];
  }
  return m;
}

TEST(SceneSurface, ShadingNormalIsSurfaceNs) {
  std::mt19937 gen(5);
  for (int meshes : {1, 3}) {
    Scene scene;
    scene.triangle_offsets.push_back(0);
    for (int k = 0; k < meshes; ++k) {
      scene.meshes.push_back(RandomMesh(gen, 20 + k, /*normals=*/k % 2 == 0));
      scene.triangle_offsets.push_back(scene.triangle_offsets.back() + uint32_t(scene.meshes.back().TriangleCount()));
    }
    std::uniform_real_distribution<float> b(0.0f, 1.0f);
    int compared = 0;
    for (uint32_t prim = 0; prim < scene.TriangleCount(); ++prim) {
      for (int s = 0; s < 8; ++s) {
        float u = b(gen), v = b(gen) * (1.0f - u);
        if (s == 0) u = 0.5f, v = 0.0f;  // halfway along the edge whose normals cancel
        const Vec3 want = scene.Surface(prim, u, v).ns, got = scene.ShadingNormal(prim, u, v);
        ASSERT_TRUE(SameBits(want, got)) << "meshes " << meshes << " prim " << prim << " u " << u << " v " << v;
        ++compared;
      }
    }
    EXPECT_GT(compared, 100);
  }
}

}  // namespace
}  // namespace lanes
