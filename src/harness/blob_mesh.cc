#include "harness/blob_mesh.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "core/rng.h"

namespace lanes {
namespace {

// ---- Value noise for the generated mesh (no dependency, deterministic everywhere) -----------

float LatticeValue(int x, int y, int z, uint64_t seed) {
  const uint64_t h = MixBits(seed ^ (uint64_t(uint32_t(x)) * 0x9E3779B97F4A7C15ULL) ^
                             (uint64_t(uint32_t(y)) * 0xC2B2AE3D27D4EB4FULL) ^
                             (uint64_t(uint32_t(z)) * 0x165667B19E3779F9ULL));
  return float(h >> 40) * 0x1.0p-24f;
}

/// Quintic fade (Perlin 2002) so the surface has no creases along lattice planes.
float Fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

float ValueNoise(Vec3 p, uint64_t seed) {
  const float fx = std::floor(p.x), fy = std::floor(p.y), fz = std::floor(p.z);
  const int x = int(fx), y = int(fy), z = int(fz);
  const float tx = Fade(p.x - fx), ty = Fade(p.y - fy), tz = Fade(p.z - fz);
  auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
  float c[2][2];
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      c[dz][dy] = lerp(LatticeValue(x, y + dy, z + dz, seed), LatticeValue(x + 1, y + dy, z + dz, seed), tx);
  return lerp(lerp(c[0][0], c[0][1], ty), lerp(c[1][0], c[1][1], ty), tz);
}

/// Fractal sum of octaves in [0, 1]: large hills with ever finer detail, like eroded rock.
float Fbm(Vec3 p, int octaves, uint64_t seed) {
  float sum = 0, amplitude = 1, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * ValueNoise(p + Vec3(17.3f * float(o)), seed + uint64_t(o));
    norm += amplitude;
    amplitude *= 0.5f;
    p = p * 2.0f;
  }
  return sum / norm;
}

}  // namespace

MeshSoA GenerateBlobMesh(uint64_t target_triangles, uint64_t seed) {
  const uint32_t n = uint32_t(std::max(1.0, std::round(std::sqrt(double(target_triangles) / 12.0))));
  const uint64_t side = uint64_t(n) + 1;
  MeshSoA mesh;
  mesh.name = "blob-" + ShortCount(target_triangles);

  // Vertices live on the integer lattice of the cube [0, n]^3's surface; keying them by their
  // lattice point shares the vertices along cube edges, which keeps the mesh watertight.
  std::unordered_map<uint64_t, uint32_t> index_of;
  index_of.reserve(size_t(6 * side * side));
  std::vector<uint32_t> lattice;  // a, b, c of each vertex, in first-use order
  auto vertex = [&](uint32_t a, uint32_t b, uint32_t c) {
    const uint64_t key = (uint64_t(a) * side + b) * side + c;
    auto [it, inserted] = index_of.emplace(key, uint32_t(lattice.size() / 3));
    if (inserted) lattice.insert(lattice.end(), {a, b, c});
    return it->second;
  };
  const uint64_t triangles = 12ull * n * n;
  mesh.i0.reserve(triangles);
  mesh.i1.reserve(triangles);
  mesh.i2.reserve(triangles);
  for (int axis = 0; axis < 3; ++axis) {
    const int u_axis = (axis + 1) % 3, v_axis = (axis + 2) % 3;
    for (uint32_t side_value : {0u, n}) {
      // (u, v, axis) is right-handed, so (i, j) order faces outwards on the far side only.
      const bool flip = side_value == 0;
      auto corner = [&](uint32_t i, uint32_t j) {
        uint32_t p[3];
        p[axis] = side_value;
        p[u_axis] = i;
        p[v_axis] = j;
        return vertex(p[0], p[1], p[2]);
      };
      for (uint32_t j = 0; j < n; ++j)
        for (uint32_t i = 0; i < n; ++i) {
          const uint32_t q00 = corner(i, j), q10 = corner(i + 1, j), q11 = corner(i + 1, j + 1),
                         q01 = corner(i, j + 1);
          const uint32_t tris[2][3] = {{q00, q10, q11}, {q00, q11, q01}};
          for (const auto& t : tris) {
            mesh.i0.push_back(t[0]);
            mesh.i1.push_back(flip ? t[2] : t[1]);
            mesh.i2.push_back(flip ? t[1] : t[2]);
          }
        }
    }
  }
  const size_t vertices = lattice.size() / 3;
  mesh.px.resize(vertices);
  mesh.py.resize(vertices);
  mesh.pz.resize(vertices);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, vertices, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k < r.end(); ++k) {
      // Equal-angle warp of the cube face makes the triangles about the same size everywhere.
      Vec3 d;
      for (int c = 0; c < 3; ++c) d[c] = std::tan((2.0f * float(lattice[3 * k + c]) / float(n) - 1.0f) * (0.25f * kPi));
      d = Normalize(d);
      const float radius = 1.0f + 1.2f * (Fbm(d * 1.5f + Vec3(5.0f), 8, seed) - 0.5f);
      mesh.px[k] = d.x * radius;
      mesh.py[k] = d.y * radius;
      mesh.pz[k] = d.z * radius;
    }
  });
  mesh.source_triangle.resize(mesh.i0.size());
  for (size_t i = 0; i < mesh.source_triangle.size(); ++i) mesh.source_triangle[i] = uint32_t(i);
  return mesh;
}

std::string ShortCount(uint64_t n) {
  if (n >= 1000000 && n % 1000000 == 0) return std::to_string(n / 1000000) + "M";
  if (n >= 1000 && n % 1000 == 0) return std::to_string(n / 1000) + "k";
  return std::to_string(n);
}

}  // namespace lanes
