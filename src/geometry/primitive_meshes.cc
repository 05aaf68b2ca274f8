#include "geometry/primitive_meshes.h"

#include <utility>

namespace lanes {
namespace {

// Appends the quad with corners c[0..3] (counter-clockwise seen from its front) and their uvs.
void AddQuad(MeshSoA* mesh, const Transform& to_world, const Vec3 (&c)[4], bool mirrored) {
  static constexpr float kUv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const uint32_t base = uint32_t(mesh->px.size());
  for (int i = 0; i < 4; ++i) {
    const Vec3 p = to_world.ApplyPoint(c[i]);
    mesh->px.push_back(p.x);
    mesh->py.push_back(p.y);
    mesh->pz.push_back(p.z);
    mesh->u.push_back(kUv[i][0]);
    mesh->v.push_back(kUv[i][1]);
  }
  // A mirroring transform reverses the winding; undo that so the front stays where the normal
  // transform puts it.
  const uint32_t tri[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& t : tri) {
    mesh->i0.push_back(base + t[0]);
    mesh->i1.push_back(base + (mirrored ? t[2] : t[1]));
    mesh->i2.push_back(base + (mirrored ? t[1] : t[2]));
    mesh->source_triangle.push_back(uint32_t(mesh->source_triangle.size()));
  }
}

}  // namespace

MeshSoA RectangleMesh(const Transform& to_world) {
  MeshSoA mesh;
  mesh.name = "rectangle";
  const Vec3 corners[4] = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  AddQuad(&mesh, to_world, corners, to_world.matrix().LinearDeterminant() < 0);
  return mesh;
}

MeshSoA CubeMesh(const Transform& to_world) {
  MeshSoA mesh;
  mesh.name = "cube";
  const bool mirrored = to_world.matrix().LinearDeterminant() < 0;
  // Each face as (normal axis, sign): corners counter-clockwise seen from outside.
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {-1.0f, 1.0f}) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      Vec3 c[4];
      const float ua[4] = {-1, 1, 1, -1}, vb[4] = {-1, -1, 1, 1};
      for (int i = 0; i < 4; ++i) {
        float p[3];
        p[axis] = sign;
        // Seen from the −axis side the (a, b) frame is mirrored, so walk it the other way.
        p[a] = sign > 0 ? ua[i] : vb[i];
        p[b] = sign > 0 ? vb[i] : ua[i];
        c[i] = Vec3(p[0], p[1], p[2]);
      }
      AddQuad(&mesh, to_world, c, mirrored);
    }
  }
  return mesh;
}

}  // namespace lanes
