#pragma once
// Generated meshes and ray sets for the wide-BVH and SIMD kernel tests, and the comparison
// of a batch's answers with the brute-force reference.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "accel/accel.h"
#include "accel/binned_sah_builder.h"
#include "harness/brute_force.h"
#include "accel/leaf_triangles.h"
#include "accel/primitive_bounds.h"
#include "core/ray_batch.h"
#include "core/rng.h"
#include "geometry/mesh_soa.h"
#include "simd/simd_targets.h"
#include "simd/traverse.h"
#include "tests/simd_target_param.h"

namespace lanes::wide_testing {

inline constexpr float kInf = std::numeric_limits<float>::infinity();
inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// ---- Meshes ---------------------------------------------------------------------------------

inline uint32_t Vertex(MeshSoA* m, Vec3 p) {
  m->px.push_back(p.x);
  m->py.push_back(p.y);
  m->pz.push_back(p.z);
  return uint32_t(m->px.size() - 1);
}

inline void Triangle(MeshSoA* m, uint32_t a, uint32_t b, uint32_t c) {
  m->i0.push_back(a);
  m->i1.push_back(b);
  m->i2.push_back(c);
}

inline Vec3 Uniform3(Pcg32& rng) { return {rng.NextFloat(), rng.NextFloat(), rng.NextFloat()}; }

inline Vec3 OnSphere(Pcg32& rng) {
  const float z = 2.0f * rng.NextFloat() - 1.0f;
  const float phi = 6.2831853f * rng.NextFloat();
  const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

/// `n` unconnected triangles of edge about `size` in origin + [0, scale]^3.
inline MeshSoA RandomSoup(size_t n, uint64_t seed, float scale = 1.0f, Vec3 origin = Vec3(0.0f),
                          float size = 0.12f) {
  Pcg32 rng(seed, 17);
  MeshSoA m;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 c = Uniform3(rng);
    uint32_t v[3];
    for (uint32_t& k : v)
      k = Vertex(&m, origin + (c + (Uniform3(rng) - Vec3(0.5f)) * size) * scale);
    Triangle(&m, v[0], v[1], v[2]);
  }
  return m;
}

/// The closed surface of [-1, 1]^3 with k x k quads per face and shared vertices, so the
/// edges between triangles, and between faces, are shared exactly.
inline MeshSoA ClosedCube(int k) {
  MeshSoA m;
  std::map<std::tuple<int, int, int>, uint32_t> ids;
  auto at = [&](int x, int y, int z) {
    auto [it, fresh] = ids.try_emplace({x, y, z}, 0u);
    if (fresh) {
      it->second = Vertex(&m, {2.0f * float(x) / float(k) - 1.0f, 2.0f * float(y) / float(k) - 1.0f,
                               2.0f * float(z) / float(k) - 1.0f});
    }
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int side : {0, k}) {
      for (int a = 0; a < k; ++a) {
        for (int b = 0; b < k; ++b) {
          auto corner = [&](int u, int v) {
            int c[3];
            c[axis] = side;
            c[(axis + 1) % 3] = u;
            c[(axis + 2) % 3] = v;
            return at(c[0], c[1], c[2]);
          };
          Triangle(&m, corner(a, b), corner(a + 1, b), corner(a + 1, b + 1));
          Triangle(&m, corner(a, b), corner(a + 1, b + 1), corner(a, b + 1));
        }
      }
    }
  }
  return m;
}

/// A closed latitude-longitude sphere of radius 1: `rings` x `segments` quads, poles shared.
inline MeshSoA ClosedSphere(int rings, int segments) {
  MeshSoA m;
  const uint32_t north = Vertex(&m, {0, 0, 1});
  std::vector<uint32_t> ring_start;
  for (int r = 1; r < rings; ++r) {
    const float theta = 3.14159265f * float(r) / float(rings);
    ring_start.push_back(uint32_t(m.VertexCount()));
    for (int s = 0; s < segments; ++s) {
      const float phi = 6.2831853f * float(s) / float(segments);
      Vertex(&m,
             {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
    }
  }
  const uint32_t south = Vertex(&m, {0, 0, -1});
  auto ring = [&](int r, int s) { return ring_start[size_t(r)] + uint32_t(s % segments); };
  for (int s = 0; s < segments; ++s) {
    Triangle(&m, north, ring(0, s), ring(0, s + 1));
    Triangle(&m, south, ring(rings - 2, s + 1), ring(rings - 2, s));
  }
  for (int r = 0; r + 1 < rings - 1; ++r) {
    for (int s = 0; s < segments; ++s) {
      Triangle(&m, ring(r, s), ring(r + 1, s), ring(r + 1, s + 1));
      Triangle(&m, ring(r, s), ring(r + 1, s + 1), ring(r, s + 1));
    }
  }
  return m;
}

/// A g x g grid of unit quads in the z = 0 plane (integer coordinates: rays along lattice
/// lines hit shared edges and vertices exactly).
inline MeshSoA FlatGrid(int g) {
  MeshSoA m;
  for (int y = 0; y <= g; ++y)
    for (int x = 0; x <= g; ++x) Vertex(&m, {float(x), float(y), 0.0f});
  for (int y = 0; y < g; ++y) {
    for (int x = 0; x < g; ++x) {
      const uint32_t a = uint32_t(y * (g + 1) + x), b = a + 1, c = a + uint32_t(g + 1), d = c + 1;
      Triangle(&m, a, b, d);
      Triangle(&m, a, d, c);
    }
  }
  return m;
}

// ---- Rays -----------------------------------------------------------------------------------

inline BBox BoundsOf(std::span<const MeshSoA* const> meshes) {
  BBox b;
  for (const MeshSoA* m : meshes) b.Extend(m->Bounds());
  return b;
}

/// From a shell around `b` (grown by its size) towards random points in it, with varied
/// direction lengths; every fourth ray gets a short [tnear, tfar].
inline std::vector<Ray> TowardsBox(const BBox& b, size_t n, uint64_t seed) {
  Pcg32 rng(seed, 23);
  const Vec3 e = b.Extent();
  std::vector<Ray> rays;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 from = b.min - e + Uniform3(rng) * e * 3.0f;
    const Vec3 to = b.min + Uniform3(rng) * e;
    Ray r{from, (to - from) * (0.3f + 3.0f * rng.NextFloat())};
    if (i % 4 == 3) {
      r.tnear = 0.2f * rng.NextFloat();
      r.tfar = r.tnear + 0.8f * rng.NextFloat();
    }
    rays.push_back(r);
  }
  return rays;
}

/// From random points inside `b`, uniformly random directions.
inline std::vector<Ray> FromInside(const BBox& b, size_t n, uint64_t seed) {
  Pcg32 rng(seed, 29);
  std::vector<Ray> rays;
  for (size_t i = 0; i < n; ++i)
    rays.push_back({b.min + Uniform3(rng) * b.Extent(), OnSphere(rng)});
  return rays;
}

/// Rays with one or two direction components exactly +0 or -0.
inline std::vector<Ray> AxisAligned(const BBox& b, size_t n, uint64_t seed) {
  Pcg32 rng(seed, 31);
  std::vector<Ray> rays;
  for (size_t i = 0; i < n; ++i) {
    Vec3 d = OnSphere(rng);
    for (size_t z = 0; z < 1 + i % 2; ++z) d[int((i / 2 + z) % 3)] = (i / 3) % 2 ? -0.0f : 0.0f;
    if (d.x == 0 && d.y == 0 && d.z == 0) d.z = -1.0f;
    rays.push_back({b.min - b.Extent() * 0.25f + Uniform3(rng) * b.Extent() * 1.5f, d});
  }
  return rays;
}

/// A pinhole camera's rays, `w` x `h` in row order, from `eye` through a window centred on
/// `at`: coherent neighbours, as the renderer's camera batches are.
inline std::vector<Ray> Pinhole(Vec3 eye, Vec3 at, Vec3 up, float fov_tan, int w, int h) {
  const Vec3 f = Normalize(at - eye), r = Normalize(Cross(f, up)), u = Cross(r, f);
  std::vector<Ray> rays;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float sx = (2.0f * (float(x) + 0.5f) / float(w) - 1.0f) * fov_tan;
      const float sy = (1.0f - 2.0f * (float(y) + 0.5f) / float(h)) * fov_tan;
      rays.push_back({eye, f + r * sx + u * sy});
    }
  }
  return rays;
}

/// `rays` with invalid ones interleaved: tfar < tnear, NaN or infinite components, a zero
/// direction, NaN interval ends. All of them must miss.
inline std::vector<Ray> WithInvalid(const std::vector<Ray>& rays) {
  std::vector<Ray> out;
  for (size_t i = 0; i < rays.size(); ++i) {
    out.push_back(rays[i]);
    if (i % 3 != 0) continue;
    Ray bad = rays[i];
    switch ((i / 3) % 8) {
      case 0:
        bad.tnear = 1.0f, bad.tfar = 0.5f;
        break;
      case 1:
        bad.origin.y = kNaN;
        break;
      case 2:
        bad.direction.x = kNaN;
        break;
      case 3:
        bad.direction.z = kInf;
        break;
      case 4:
        bad.origin.x = -kInf;
        break;
      case 5:
        bad.direction = Vec3(0.0f);
        break;
      case 6:
        bad.tnear = kNaN;
        break;
      default:
        bad.tfar = kNaN;
        break;
    }
    out.push_back(bad);
  }
  return out;
}

inline RayBatch ToRayBatch(const std::vector<Ray>& rays) {
  RayBatch batch;
  batch.Resize(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) batch.Set(i, rays[i]);
  return batch;
}

// ---- Building without the facade -------------------------------------------------------------

/// The binary tree and leaf triangles of `meshes`, as the facade builds them.
struct BinaryScene {
  Bvh2 bvh;
  LeafTriangles tris;
};

inline BinaryScene BuildBinary(std::span<const MeshSoA* const> meshes,
                               const BinnedSahConfig& config = {}) {
  const std::vector<uint32_t> offsets = MeshTriangleOffsets(meshes);
  TreeVector<BBox> boxes;
  TreeVector<Vec3> centroids;
  ComputePrimitiveBounds(meshes, offsets, &boxes, &centroids);
  BinaryScene s;
  s.bvh = BuildBinnedSah(boxes, centroids, config);
  s.tris = PackLeafTriangles(meshes, offsets, s.bvh.prim_indices);
  return s;
}

// ---- Comparing with the reference ------------------------------------------------------------

/// The answers a ray set is checked against: the independent double-precision reference
/// (harness/brute_force.h) with its verdicts on what float rounding may decide either way,
/// and the binary tree's scalar float traversal, which every kernel must match bit for bit.
struct Reference {
  RayBatch rays;
  HitBatch hits;                  ///< the double-precision reference's closest hits
  std::vector<uint8_t> occluded;  ///< and its any-hit answers
  std::vector<RayVerdict> verdicts;
  HitBatch float_hits;  ///< the binary tree's answers
  std::vector<uint8_t> float_occluded;
};

/// `with_binary_tree` false leaves the binary tree's answers empty, and ExpectSameAnswers
/// checks against the double-precision reference alone (for meshes too big to build twice).
inline Reference MakeReference(std::span<const MeshSoA* const> meshes,
                               const std::vector<Ray>& rays, bool with_binary_tree = true) {
  Reference ref;
  ref.rays = ToRayBatch(rays);
  ref.hits.Resize(rays.size());
  ref.occluded.resize(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) {
    ref.verdicts.push_back(BruteForceJudge(meshes, rays[i]));
    const TriangleHit h = ref.verdicts.back().closest();  // as BruteForceIntersect / Occluded
    ref.hits.t[i] = h.t, ref.hits.u[i] = h.u, ref.hits.v[i] = h.v, ref.hits.prim[i] = h.prim;
    ref.occluded[i] = h.Hit() ? 1 : 0;
  }
  if (with_binary_tree) {
    const Accel binary = Accel::Build(meshes, AccelOptions{2});
    binary.Intersect(ref.rays, &ref.float_hits);
    binary.Occluded(ref.rays, &ref.float_occluded);
  }
  return ref;
}

/// Counts of what a comparison saw, so a test can insist its rays did hit things.
struct Agreement {
  size_t hits = 0, occluded = 0, ties = 0;
};

/// Every answer must be one the double-precision reference accepts (RayVerdict: its hit or
/// miss, t, u, v within float rounding, or either answer where rounding decides). And the
/// float kernels agree bit for bit: closest hits equal the binary tree's (t, u, v, prim),
/// except at a tie (another prim at the same t within 1e-6 relative, both hits), and any-hit
/// answers are equal. Reports at most a few failures per call; the tallies are the
/// double-precision reference's.
inline Agreement ExpectSameAnswers(const Reference& ref, const HitBatch& hits,
                                   const std::vector<uint8_t>& occluded, const std::string& what) {
  Agreement a;
  EXPECT_EQ(hits.size(), ref.rays.size()) << what;
  EXPECT_EQ(occluded.size(), ref.rays.size()) << what;
  if (hits.size() != ref.rays.size() || occluded.size() != ref.rays.size()) return a;
  const bool exact = ref.float_hits.size() == ref.rays.size();
  int failures = 0;
  for (size_t i = 0; i < ref.rays.size() && failures < 5; ++i) {
    const RayVerdict& verdict = ref.verdicts[i];
    const bool accepted = verdict.AcceptsClosest({hits.t[i], hits.u[i], hits.v[i], hits.prim[i]}) &&
                          verdict.AcceptsOccluded(occluded[i] != 0);
    bool ok = accepted;
    if (hits.prim[i] == kInvalidPrim) ok = ok && hits.t[i] == kInf && hits.u[i] == 0.0f && hits.v[i] == 0.0f;
    if (exact) {
      const HitBatch& want = ref.float_hits;
      ok = ok && occluded[i] == ref.float_occluded[i];
      if (hits.prim[i] == want.prim[i]) {
        ok = ok && (hits.prim[i] == kInvalidPrim ||
                    (hits.t[i] == want.t[i] && hits.u[i] == want.u[i] && hits.v[i] == want.v[i]));
      } else {
        const bool tie = hits.prim[i] != kInvalidPrim && want.prim[i] != kInvalidPrim &&
                         std::fabs(hits.t[i] - want.t[i]) <= 1e-6f * std::fabs(want.t[i]);
        ok = ok && tie;
        a.ties += tie;
      }
    }
    a.hits += ref.hits.prim[i] != kInvalidPrim;
    a.occluded += ref.occluded[i];
    if (!ok) {
      ++failures;
      const Ray r = ref.rays.Get(i);
      std::string binary;
      if (exact) {
        binary = ", binary tree prim " + std::to_string(ref.float_hits.prim[i]) + " t " +
                 std::to_string(ref.float_hits.t[i]) + " occluded " + std::to_string(int(ref.float_occluded[i]));
      }
      ADD_FAILURE() << what << ": ray " << i << " o=(" << r.origin.x << ", " << r.origin.y << ", "
                    << r.origin.z << ") d=(" << r.direction.x << ", " << r.direction.y << ", "
                    << r.direction.z << ") [" << r.tnear << ", " << r.tfar << "]: got prim "
                    << hits.prim[i] << " t " << hits.t[i] << " u " << hits.u[i] << " v "
                    << hits.v[i] << " occluded " << int(occluded[i]) << binary
                    << (accepted ? "" : ", not a right answer:") << " reference prim "
                    << ref.hits.prim[i] << " t " << ref.hits.t[i] << " u " << ref.hits.u[i] << " v "
                    << ref.hits.v[i] << " occluded " << int(ref.occluded[i]);
    }
  }
  return a;
}

/// Runs `body(name)` with dynamic dispatch forced to each SIMD target this machine runs,
/// restoring "auto" afterwards even when the body fails. Inside a per-target test
/// (testing::SimdTargetTest) it runs `body` once, on that test's target.
template <typename Body>
void ForEachSimdTarget(Body&& body) {
  if (const std::string* target = testing::SimdTargetTest::Current()) {
    SCOPED_TRACE("SIMD target " + *target);
    body(*target);
    return;
  }
  struct Restore {
    ~Restore() { ForceSimdTarget("auto"); }
  } restore;
  const std::vector<std::string> names = AvailableSimdTargetNames();
  ASSERT_FALSE(names.empty());
  for (const std::string& name : names) {
    ASSERT_TRUE(ForceSimdTarget(name)) << name;
    SCOPED_TRACE("SIMD target " + name);
    body(name);
  }
}

inline constexpr int kWideWidths[] = {4, 8, 16};
inline constexpr TraceKernel kAllKernels[] = {TraceKernel::kSingle,  TraceKernel::kPacket4,
                                              TraceKernel::kPacket8, TraceKernel::kPacket16,
                                              TraceKernel::kHybrid,  TraceKernel::kAuto};

// ---- Every kernel, width and target at once ---------------------------------------------------

inline std::string Label(const std::string& what, int width, TraceKernel kernel) {
  return what + " width " + std::to_string(width) + " kernel " + TraceKernelName(kernel);
}

/// All kernels, widths (4, 8, 16, or `widths`; 2 is the binary tree's scalar traversal) and
/// SIMD targets on every ray set; returns the reference's tallies summed over the sets, so
/// callers can insist on hits.
inline Agreement ExpectAllKernelsMatch(std::span<const MeshSoA* const> meshes,
                                       const std::vector<std::vector<Ray>>& ray_sets,
                                       const std::string& what,
                                       std::span<const int> widths = kWideWidths) {
  std::vector<Reference> refs;
  for (const auto& rays : ray_sets) refs.push_back(MakeReference(meshes, rays));
  std::vector<Accel> accels;
  for (int width : widths) accels.push_back(Accel::Build(meshes, AccelOptions{width}));
  Agreement total;
  std::string tallied;  // the first target visited: the tallies are the reference's, counted once
  ForEachSimdTarget([&](const std::string& target) {
    if (tallied.empty()) tallied = target;
    for (size_t w = 0; w < accels.size(); ++w) {
      ASSERT_EQ(accels[w].stats().bvh_width, widths[w]);
      for (TraceKernel kernel : kAllKernels) {
        for (size_t s = 0; s < refs.size(); ++s) {
          HitBatch hits;
          std::vector<uint8_t> occluded;
          accels[w].Intersect(refs[s].rays, &hits, kernel);
          accels[w].Occluded(refs[s].rays, &occluded, kernel);
          const Agreement a =
              ExpectSameAnswers(refs[s], hits, occluded,
                                Label(what + " set " + std::to_string(s), widths[w], kernel));
          if (target == tallied && w == 0 && kernel == TraceKernel::kSingle) {
            total.hits += a.hits;
            total.occluded += a.occluded;
          }
        }
      }
      // The automatic kernel's 32-ray packets (SimdKernel::kHybrid32), which it takes for
      // batches that promise runs of rays through one pixel. These rays do not keep that
      // promise, and the hits must not depend on it.
      for (size_t s = 0; s < refs.size(); ++s) {
        TraceOptions promised;
        promised.coherent_run = kHybrid32Rays;
        HitBatch hits;
        std::vector<uint8_t> occluded;
        accels[w].Intersect(refs[s].rays, &hits, TraceKernel::kAuto, promised);
        accels[w].Occluded(refs[s].rays, &occluded, TraceKernel::kAuto, promised);
        ExpectSameAnswers(refs[s], hits, occluded,
                          Label(what + " set " + std::to_string(s) + " (runs of 32)", widths[w],
                                TraceKernel::kAuto));
      }
    }
  });
  return total;
}

}  // namespace lanes::wide_testing
