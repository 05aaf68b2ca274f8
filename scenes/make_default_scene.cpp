// Writes the bundled default scene's mesh: a (3, 7) torus knot tube with smooth normals,
// standing on a ground square. Usage: lanes_make_default_scene OUT.obj
// The committed scenes/default/knot.obj was made with it; rerun to regenerate.
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/frame.h"
#include "core/vec.h"

namespace {

using lanes::Vec3;

/// Point on a (p, q) torus knot at parameter t in [0, 2π).
Vec3 KnotPoint(float t, int p, int q) {
  const float r = 2.0f + std::cos(q * t);
  return {r * std::cos(p * t), r * std::sin(p * t), -std::sin(q * t)};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.obj\n", argv[0]);
    return 2;
  }
  FILE* f = std::fopen(argv[1], "w");
  if (!f) {
    std::perror(argv[1]);
    return 1;
  }
  constexpr int kP = 3, kQ = 7, kAlong = 300, kAround = 14;
  constexpr float kTube = 0.35f, kScale = 0.3f, kLift = 0.41f;
  std::fprintf(f, "# (%d, %d) torus knot, written by lanes_make_default_scene\n", kP, kQ);
  // Tube rings in a parallel-transported frame (no sudden flips, so no visible seams); the
  // twist left over when the loop closes is spread evenly along it.
  std::vector<Vec3> centre(kAlong), tangent(kAlong), normal(kAlong);
  for (int i = 0; i < kAlong; ++i) {
    const float t = 2.0f * lanes::kPi * float(i) / kAlong;
    centre[i] = KnotPoint(t, kP, kQ);
    tangent[i] = lanes::Normalize(KnotPoint(t + 1e-3f, kP, kQ) - KnotPoint(t - 1e-3f, kP, kQ));
  }
  normal[0] = lanes::Frame(tangent[0]).s;
  for (int i = 1; i <= kAlong; ++i) {
    const Vec3 tan = tangent[i % kAlong];
    const Vec3 prev = normal[i - 1];
    const Vec3 n = lanes::Normalize(prev - tan * lanes::Dot(prev, tan));
    if (i < kAlong) normal[i] = n;
    else {
      // Angle from the transported normal back to the start normal, about the tangent.
      const Vec3 b = lanes::Cross(tan, n);
      const float twist = std::atan2(lanes::Dot(normal[0], b), lanes::Dot(normal[0], n));
      for (int k = 1; k < kAlong; ++k) {
        const float a = twist * float(k) / kAlong;
        const Vec3 bk = lanes::Cross(tangent[k], normal[k]);
        normal[k] = normal[k] * std::cos(a) + bk * std::sin(a);
      }
    }
  }
  for (int i = 0; i < kAlong; ++i) {
    const Vec3 bitangent = lanes::Cross(tangent[i], normal[i]);
    for (int j = 0; j < kAround; ++j) {
      const float a = 2.0f * lanes::kPi * float(j) / kAround;
      const Vec3 n = normal[i] * std::cos(a) + bitangent * std::sin(a);
      const Vec3 p = (centre[i] + n * kTube) * kScale;
      // Knot's z axis becomes world y (up); lift it onto the ground.
      std::fprintf(f, "v %.5f %.5f %.5f\n", p.x, p.z + kLift, p.y);
      std::fprintf(f, "vn %.4f %.4f %.4f\n", n.x, n.z, n.y);
    }
  }
  for (int i = 0; i < kAlong; ++i)
    for (int j = 0; j < kAround; ++j) {
      const int a = i * kAround + j + 1, b = i * kAround + (j + 1) % kAround + 1;
      const int c = ((i + 1) % kAlong) * kAround + j + 1, d = ((i + 1) % kAlong) * kAround + (j + 1) % kAround + 1;
      std::fprintf(f, "f %d//%d %d//%d %d//%d %d//%d\n", a, a, c, c, d, d, b, b);
    }
  // Ground square at y = 0, normal up.
  const int base = kAlong * kAround;
  const float g = 6.0f;
  std::fprintf(f, "v %g 0 %g\nv %g 0 %g\nv %g 0 %g\nv %g 0 %g\nvn 0 1 0\n", -g, -g, -g, g, g, g, g, -g);
  std::fprintf(f, "f %d//%d %d//%d %d//%d %d//%d\n", base + 1, base + 1, base + 2, base + 1, base + 3,
               base + 1, base + 4, base + 1);
  std::fclose(f);
  return 0;
}
