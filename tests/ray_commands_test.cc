// `lanes rays` and `lanes trace` end to end: ray sets written, traced by every kernel, BVH
// width and available SIMD target, and the hits files agree with brute force; the JSON
// report; exit status 2 for bad arguments and 1 (naming the file) for bad files. Also the
// ray sets themselves (harness/ray_sets.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "harness/brute_force.h"
#include "geometry/obj_loader.h"
#include "io/ray_file.h"
#include "harness/blob_mesh.h"
#include "harness/kernel_checks.h"
#include "harness/ray_sets.h"
#include "simd/simd_targets.h"
#include "tests/simd_target_param.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::RunLanesBinary;

constexpr RayKind kKinds[] = {RayKind::kPrimary, RayKind::kShadow, RayKind::kDiffuse};
constexpr const char* kKernelNames[] = {"single", "packet4", "packet8", "packet16", "hybrid", "auto"};

/// `mesh` as OBJ text with a zero-area face before the first triangle and another half-way,
/// so OBJ face order and mesh order differ: mesh triangle i is face i + 1, or i + 2 from the
/// second half on.
std::string ObjWithDegenerateFaces(const MeshSoA& mesh) {
  std::string obj = "# generated test mesh\n";
  char line[128];
  for (size_t v = 0; v < mesh.VertexCount(); ++v) {
    std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", mesh.px[v], mesh.py[v], mesh.pz[v]);
    obj += line;
  }
  const size_t half = mesh.TriangleCount() / 2;
  for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
    if (t == 0 || t == half) obj += "f 1 1 2\n";
    std::snprintf(line, sizeof line, "f %u %u %u\n", mesh.i0[t] + 1, mesh.i1[t] + 1, mesh.i2[t] + 1);
    obj += line;
  }
  return obj;
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

/// A mesh on disk, its three ray sets made by the binary, and brute-force answers to them.
class RayCommandsEnv {
 public:
  static RayCommandsEnv& Get() {
    static RayCommandsEnv env;
    return env;
  }
  std::string File(const std::string& name) const { return (dir_ / name).string(); }
  std::string RaysFile(RayKind kind) const { return File(std::string(RayKindName(kind)) + ".rays"); }
  const RayFile& rays(RayKind kind) const { return rays_[int(kind)]; }
  /// Expected hits file contents (OBJ face indices), from brute force.
  const HitFile& expected(RayKind kind) const { return expected_[int(kind)]; }
  const MeshSoA& mesh() const { return mesh_; }
  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }
  ~RayCommandsEnv() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

 private:
  RayCommandsEnv() {
    dir_ = std::filesystem::temp_directory_path() / ("lanes-raycommands-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    testing::WriteFile(File("mesh.obj"), ObjWithDegenerateFaces(GenerateBlobMesh(1200)));
    mesh_ = LoadObj(File("mesh.obj"));
    const MeshSoA* meshes[] = {&mesh_};
    for (RayKind kind : kKinds) {
      const auto r = RunLanesBinary("rays " + Quote(File("mesh.obj")) + " --kind " + RayKindName(kind) +
                                    " --width 24 --height 16 -o " + Quote(RaysFile(kind)));
      if (r.status != 0) {
        ok_ = false;
        error_ += r.output;
        continue;
      }
      RayFile& rays = rays_[int(kind)];
      rays = ReadRayFile(RaysFile(kind));
      HitFile& hits = expected_[int(kind)];
      hits.kind = kind;
      hits.t.assign(rays.rays.size(), std::numeric_limits<float>::infinity());
      hits.prim.assign(rays.rays.size(), IsOcclusionKind(kind) ? 0u : kInvalidPrim);
      for (size_t i = 0; i < rays.rays.size(); ++i) {
        if (!IsValidRay(rays.rays, i)) continue;
        if (IsOcclusionKind(kind)) {
          hits.prim[i] = BruteForceAny(meshes, rays.rays.Get(i)) ? 1 : 0;
        } else {
          const TriangleHit h = BruteForceClosest(meshes, rays.rays.Get(i));
          hits.t[i] = h.t;
          if (h.Hit()) hits.prim[i] = mesh_.source_triangle[h.prim];
        }
      }
    }
  }

  std::filesystem::path dir_;
  MeshSoA mesh_;
  RayFile rays_[3];
  HitFile expected_[3];
  bool ok_ = true;
  std::string error_;
};

/// Compares a hits file with the brute-force one: the same prim (t within rounding), or a
/// different prim only at a tie in t.
void ExpectHitsMatch(const HitFile& got, const HitFile& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  EXPECT_EQ(got.kind, want.kind) << what;
  int reported = 0;
  for (size_t i = 0; i < want.size(); ++i) {
    bool same;
    if (IsOcclusionKind(want.kind) || want.prim[i] == kInvalidPrim || got.prim[i] == kInvalidPrim) {
      same = got.prim[i] == want.prim[i];
    } else {
      same = std::fabs(got.t[i] - want.t[i]) <= 1e-5f * std::fabs(want.t[i]);
    }
    if (!same && reported++ < 5)
      ADD_FAILURE() << what << ": record " << i << " prim " << got.prim[i] << " t " << got.t[i] << ", expected prim "
                    << want.prim[i] << " t " << want.t[i];
  }
}

TEST(RayCommands, RaysFilesHaveTheRequestedLayout) {
  const auto& env = RayCommandsEnv::Get();
  ASSERT_TRUE(env.ok()) << env.error();
  for (RayKind kind : kKinds) {
    const RayFile& f = env.rays(kind);
    EXPECT_EQ(f.kind, kind);
    EXPECT_EQ(f.width, 24u);
    EXPECT_EQ(f.height, 16u);
    EXPECT_EQ(f.rays.size(), 24u * 16u);
  }
  // Primary rays all valid; secondary rays exactly where the primary ray hit.
  const HitFile& primary = env.expected(RayKind::kPrimary);
  EXPECT_EQ(CountValidRays(env.rays(RayKind::kPrimary).rays), 24u * 16u);
  size_t hits = 0;
  for (size_t i = 0; i < primary.size(); ++i) {
    const bool hit = primary.prim[i] != kInvalidPrim;
    hits += hit;
    EXPECT_EQ(IsValidRay(env.rays(RayKind::kShadow).rays, i), hit) << i;
    EXPECT_EQ(IsValidRay(env.rays(RayKind::kDiffuse).rays, i), hit) << i;
  }
  EXPECT_GT(hits, primary.size() / 4);  // the camera frames the mesh
  EXPECT_LT(hits, primary.size());      // with some background
}

TEST(RayCommands, SourceTriangleSkipsDegenerateFaces) {
  const auto& env = RayCommandsEnv::Get();
  const MeshSoA& mesh = env.mesh();
  ASSERT_EQ(mesh.TriangleCount(), 1200u);
  EXPECT_EQ(mesh.dropped_degenerate, 2u);
  for (uint32_t i = 0; i < 1200; ++i) ASSERT_EQ(mesh.source_triangle[i], i < 600 ? i + 1 : i + 2) << i;
}

/// Per target through the binary's --simd flag (the fixture forces this process's dispatch too).
using RayCommandsPerTarget = testing::SimdTargetTest;

TEST_P(RayCommandsPerTarget, EveryKernelAndWidthMatchesBruteForce) {
  const auto& env = RayCommandsEnv::Get();
  ASSERT_TRUE(env.ok()) << env.error();
  const std::string target = GetParam();
  const std::string hits_path = env.File("out-" + target + ".hits");
  for (RayKind kind : kKinds)
    for (int width : kBvhWidths)
      for (const char* kernel : kKernelNames) {
        const std::string what = std::string(RayKindName(kind)) + " " + kernel + " BVH" + std::to_string(width) +
                                 " " + target;
        std::filesystem::remove(hits_path);
        const auto r = RunLanesBinary("trace " + Quote(env.File("mesh.obj")) + " " + Quote(env.RaysFile(kind)) +
                                      " --kernel " + kernel + " --bvh-width " + std::to_string(width) + " --simd " +
                                      target + " --min-time 0 -o " + Quote(hits_path));
        ASSERT_EQ(r.status, 0) << what << "\n" << r.output;
        ExpectHitsMatch(ReadHitFile(hits_path), env.expected(kind), what);
      }
}

LANES_INSTANTIATE_PER_SIMD_TARGET(RayCommandsPerTarget);

std::string JsonValue(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\": ";
  const size_t at = json.find(k);
  if (at == std::string::npos) return "<missing>";
  const size_t begin = at + k.size();
  const size_t end = json.find_first_of(",}", begin);
  std::string v = json.substr(begin, end - begin);
  if (!v.empty() && v.front() == '"') v = v.substr(1, v.size() - 2);
  return v;
}

/// The report in a command's output, which mixes in stderr (warnings): the one line that is
/// a JSON object, or "" if there is none.
std::string JsonReportLine(const std::string& output) {
  std::string json;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line.front() == '{' && line.back() == '}') json = line;
  return json;
}

TEST(RayCommands, TraceJsonReport) {
  const auto& env = RayCommandsEnv::Get();
  ASSERT_TRUE(env.ok()) << env.error();
  const auto r = RunLanesBinary("trace " + Quote(env.File("mesh.obj")) + " " + Quote(env.RaysFile(RayKind::kDiffuse)) +
                                " --kernel packet8 --bvh-width 4 --simd scalar --threads 1 --min-time 0.01 --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string json = JsonReportLine(r.output);
  ASSERT_FALSE(json.empty()) << r.output;
  EXPECT_EQ(JsonValue(json, "rays"), std::to_string(CountValidRays(env.rays(RayKind::kDiffuse).rays)));
  EXPECT_EQ(JsonValue(json, "records"), "384");
  EXPECT_EQ(JsonValue(json, "kind"), "diffuse");
  EXPECT_EQ(JsonValue(json, "kernel"), "packet8");
  // Highway's portable baseline is SCALAR (1 lane) under GCC and EMU128 (4 emulated lanes)
  // under clang, which the sanitizer build uses.
  const std::string simd = JsonValue(json, "simd");
  EXPECT_TRUE(simd == "EMU128" || simd == "SCALAR") << simd;
  EXPECT_EQ(JsonValue(json, "lanes"), simd == "EMU128" ? "4" : "1");
  EXPECT_EQ(JsonValue(json, "bvh_width"), "4");
  EXPECT_EQ(JsonValue(json, "threads"), "1");
  EXPECT_GT(std::stod(JsonValue(json, "seconds")), 0.0);
  EXPECT_GT(std::stod(JsonValue(json, "mrays_per_s")), 0.0);
  EXPECT_GE(std::stoi(JsonValue(json, "passes")), 3);
  // Without --json: the figures a person looks for.
  const auto text = RunLanesBinary("trace " + Quote(env.File("mesh.obj")) + " " +
                                   Quote(env.RaysFile(RayKind::kShadow)) + " --min-time 0");
  ASSERT_EQ(text.status, 0) << text.output;
  for (const char* s : {"Mrays/s", "kernel auto", "float lanes", "BVH width", "occluded"})
    EXPECT_NE(text.output.find(s), std::string::npos) << s << " in " << text.output;
}

TEST(RayCommands, BvhTakesSimdAndWidth) {
  const auto& env = RayCommandsEnv::Get();
  const auto r = RunLanesBinary("bvh " + Quote(env.File("mesh.obj")) + " --bvh-width 8 --simd scalar --json");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\"bvh_width\""), std::string::npos) << r.output;
  EXPECT_EQ(JsonValue(r.output, "triangles"), "1200");
}

/// `mesh` as a big-endian binary PLY (so the byte swapping is on the path too).
std::string BinaryPly(const MeshSoA& mesh) {
  std::string out = "ply\nformat binary_big_endian 1.0\nelement vertex " + std::to_string(mesh.VertexCount()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                    std::to_string(mesh.TriangleCount()) + "\nproperty list uchar uint vertex_indices\nend_header\n";
  auto put = [&](auto value) {
    char b[sizeof value];
    std::memcpy(b, &value, sizeof value);
    for (size_t i = sizeof value; i-- > 0;) out += b[i];
  };
  for (size_t i = 0; i < mesh.VertexCount(); ++i) {
    put(mesh.px[i]);
    put(mesh.py[i]);
    put(mesh.pz[i]);
  }
  for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
    put(uint8_t(3));
    put(mesh.i0[t]);
    put(mesh.i1[t]);
    put(mesh.i2[t]);
  }
  return out;
}

// The same triangles as PLY: rays, hits and the tree as from the OBJ.
TEST(RayCommands, PlyMeshGivesTheObjsRaysHitsAndTree) {
  const auto& env = RayCommandsEnv::Get();
  ASSERT_TRUE(env.ok()) << env.error();
  const std::string ply = env.File("mesh.ply");
  testing::WriteFile(ply, BinaryPly(env.mesh()));
  for (RayKind kind : kKinds) {
    const std::string rays = env.File(std::string("ply-") + RayKindName(kind) + ".rays");
    const std::string hits = env.File(std::string("ply-") + RayKindName(kind) + ".hits");
    const auto r = RunLanesBinary("rays " + Quote(ply) + " --kind " + RayKindName(kind) +
                                  " --width 24 --height 16 -o " + Quote(rays));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(testing::ReadFile(rays), testing::ReadFile(env.RaysFile(kind))) << RayKindName(kind);
    const auto t = RunLanesBinary("trace " + Quote(ply) + " " + Quote(env.RaysFile(kind)) + " --min-time 0 -o " +
                                  Quote(hits));
    ASSERT_EQ(t.status, 0) << t.output;
    ExpectHitsMatch(ReadHitFile(hits), env.expected(kind), std::string("ply ") + RayKindName(kind));
  }
  const auto obj = RunLanesBinary("bvh " + Quote(env.File("mesh.obj")) + " --json");
  const auto bvh = RunLanesBinary("bvh " + Quote(ply) + " --json");
  ASSERT_EQ(bvh.status, 0) << bvh.output;
  EXPECT_EQ(JsonValue(bvh.output, "triangles"), "1200");
  EXPECT_EQ(JsonValue(bvh.output, "sah_cost"), JsonValue(obj.output, "sah_cost"));
  EXPECT_EQ(JsonValue(bvh.output, "interior_nodes"), JsonValue(obj.output, "interior_nodes"));
}

// Without --bvh-width, trace and bvh measure the tree the renderer uses, not the binary one.
TEST(RayCommands, DefaultBvhWidthIsTheRenderers) {
  const auto& env = RayCommandsEnv::Get();
  ASSERT_TRUE(env.ok()) << env.error();
  const std::string expected = std::to_string(AccelOptions{}.bvh_width);
  const auto bvh = RunLanesBinary("bvh " + Quote(env.File("mesh.obj")) + " --json");
  ASSERT_EQ(bvh.status, 0) << bvh.output;
  EXPECT_EQ(JsonValue(bvh.output, "bvh_width"), expected) << bvh.output;
  const auto trace = RunLanesBinary("trace " + Quote(env.File("mesh.obj")) + " " +
                                    Quote(env.RaysFile(RayKind::kPrimary)) + " --min-time 0 --json");
  ASSERT_EQ(trace.status, 0) << trace.output;
  const std::string json = JsonReportLine(trace.output);
  EXPECT_EQ(JsonValue(json, "bvh_width"), expected) << trace.output;
}

// --stats adds the counting walk's figures, which must agree with the facade's own count.
TEST(RayCommands, TraceStatsCountTheWalk) {
  const auto& env = RayCommandsEnv::Get();
  ASSERT_TRUE(env.ok()) << env.error();
  const auto r = RunLanesBinary("trace " + Quote(env.File("mesh.obj")) + " " +
                                Quote(env.RaysFile(RayKind::kDiffuse)) + " --bvh-width 8 --min-time 0 --stats --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string json = JsonReportLine(r.output);
  const MeshSoA mesh = LoadObj(env.File("mesh.obj"));
  const MeshSoA* list[] = {&mesh};
  const Accel accel = Accel::Build(list, AccelOptions{8});
  const RayFile& rays = env.rays(RayKind::kDiffuse);
  const WalkCounts counts = accel.CountWalks(rays.rays, false);
  ASSERT_GT(counts.rays, 0u);
  EXPECT_EQ(counts.rays, CountValidRays(rays.rays));
  // The report prints six significant digits.
  const auto expect_per_ray = [&](const char* key, uint64_t total) {
    const double want = double(total) / double(counts.rays);
    EXPECT_NEAR(std::stod(JsonValue(json, key)), want, 1e-5 * want) << key << " in " << json;
  };
  expect_per_ray("nodes_per_ray", counts.nodes);
  expect_per_ray("leaves_per_ray", counts.leaves);
  expect_per_ray("triangles_per_ray", counts.triangles);
  const auto text = RunLanesBinary("trace " + Quote(env.File("mesh.obj")) + " " +
                                   Quote(env.RaysFile(RayKind::kShadow)) + " --min-time 0 --stats");
  ASSERT_EQ(text.status, 0) << text.output;
  EXPECT_NE(text.output.find("per ray"), std::string::npos) << text.output;
}

TEST(RayCommands, BadArgumentsExit2) {
  const auto& env = RayCommandsEnv::Get();
  const std::string mesh = Quote(env.File("mesh.obj"));
  const std::string rays = Quote(env.RaysFile(RayKind::kPrimary));
  const std::string out = Quote(env.File("x.rays"));
  const std::vector<std::string> cases = {
      "rays " + mesh + " --kind bogus -o " + out,
      "rays " + mesh + " -o " + out,
      "rays " + mesh + " --kind primary",
      "rays --kind primary -o " + out,
      "rays " + mesh + " " + mesh + " --kind primary -o " + out,
      "rays " + mesh + " --kind primary --width 0 -o " + out,
      "rays " + mesh + " --kind primary --height 12x -o " + out,
      "rays " + mesh + " --kind primary --bogus -o " + out,
      "rays " + mesh + " --kind",
      "trace " + mesh,
      "trace " + mesh + " " + rays + " " + rays,
      "trace " + mesh + " " + rays + " --kernel packet3",
      "trace " + mesh + " " + rays + " --bvh-width 3",
      "trace " + mesh + " " + rays + " --bvh-width 32",
      "trace " + mesh + " " + rays + " --simd neon",
      "trace " + mesh + " " + rays + " --threads 0",
      "trace " + mesh + " " + rays + " --min-time -1",
      "trace " + mesh + " " + rays + " --min-time soon",
      "trace " + mesh + " " + rays + " --kernel",
      "trace " + mesh + " " + rays + " --fast",
      "trace " + mesh + " " + rays + " --stats --bvh-width 2",
      "bvh " + mesh + " --bvh-width 5",
      "bvh " + mesh + " --simd neon",
      "bench-simd --width 0",
      "bench-simd " + mesh + " " + mesh,
      "bench-simd --bvh-width 6",
  };
  for (const std::string& args : cases) {
    const auto r = RunLanesBinary(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("usage:"), std::string::npos) << args << "\n" << r.output;
  }
  EXPECT_FALSE(std::filesystem::exists(env.File("x.rays")));
}

TEST(RayCommands, BadFilesExit1NamingTheFile) {
  const auto& env = RayCommandsEnv::Get();
  ASSERT_TRUE(env.ok()) << env.error();
  const std::string mesh = env.File("mesh.obj");
  const std::string rays = env.RaysFile(RayKind::kPrimary);
  testing::WriteFile(env.File("garbage.rays"), "this is not a ray file, it is text of some length....");
  {
    std::ifstream in(rays, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    testing::WriteFile(env.File("cut.rays"), s.str().substr(0, 32 + 100 * 32 + 5));
  }
  HitFile h;
  h.t = {1.0f};
  h.prim = {0u};
  WriteHitFile(env.File("a.hits"), h);
  struct Case {
    std::string args, file;
  };
  const std::vector<Case> cases = {
      {"trace " + Quote(mesh) + " " + Quote(env.File("missing.rays")), env.File("missing.rays")},
      {"trace " + Quote(mesh) + " " + Quote(env.File("garbage.rays")), env.File("garbage.rays")},
      {"trace " + Quote(mesh) + " " + Quote(env.File("cut.rays")), env.File("cut.rays")},
      {"trace " + Quote(mesh) + " " + Quote(env.File("a.hits")), env.File("a.hits")},
      {"trace " + Quote(env.File("missing.obj")) + " " + Quote(rays), env.File("missing.obj")},
      {"trace " + Quote(env.File("garbage.rays")) + " " + Quote(rays), env.File("garbage.rays")},
      {"trace " + Quote(mesh) + " " + Quote(rays) + " --min-time 0 -o " + Quote(env.File("no/dir/x.hits")),
       env.File("no/dir/x.hits")},
      {"rays " + Quote(env.File("missing.obj")) + " --kind primary -o " + Quote(env.File("y.rays")),
       env.File("missing.obj")},
      {"rays " + Quote(mesh) + " --kind shadow --width 8 --height 8 -o " + Quote(env.File("no/dir/y.rays")),
       env.File("no/dir/y.rays")},
      {"bench-simd " + Quote(env.File("missing.obj")), env.File("missing.obj")},
  };
  for (const Case& c : cases) {
    const auto r = RunLanesBinary(c.args);
    EXPECT_EQ(r.status, 1) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.file), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_EQ(r.output.find("usage:"), std::string::npos) << c.args << "\n" << r.output;
  }
  EXPECT_FALSE(std::filesystem::exists(env.File("y.rays")));
}

// ---- The ray sets themselves ----------------------------------------------------------------

TEST(RaySets, DeterministicAndSeeded) {
  const MeshSoA mesh = GenerateBlobMesh(3000);
  const MeshSoA* meshes[] = {&mesh};
  const Accel accel = Accel::Build(meshes);
  const RaySets a = MakeRaySets(mesh, accel, 32, 20, 5);
  const RaySets b = MakeRaySets(mesh, accel, 32, 20, 5);
  const RaySets c = MakeRaySets(mesh, accel, 32, 20, 6);
  for (RayKind kind : kKinds) {
    EXPECT_EQ(a.Get(kind).dx, b.Get(kind).dx) << RayKindName(kind);
    EXPECT_EQ(a.Get(kind).oz, b.Get(kind).oz) << RayKindName(kind);
  }
  EXPECT_EQ(a.primary.dx, c.primary.dx);  // the seed only moves the diffuse directions
  EXPECT_EQ(a.shadow.dy, c.shadow.dy);
  EXPECT_NE(a.diffuse.dx, c.diffuse.dx);
}

TEST(RaySets, GeometryOfEachKind) {
  const MeshSoA mesh = GenerateBlobMesh(3000);
  const MeshSoA* meshes[] = {&mesh};
  const Accel accel = Accel::Build(meshes);
  const RaySets sets = MakeRaySets(mesh, accel, 40, 30);
  ASSERT_EQ(sets.primary.size(), 1200u);
  HitBatch primary_hits;
  IntersectInBatches(accel, sets.primary, &primary_hits, TraceKernel::kAuto, 64);
  // The centre pixel looks at the middle of the blob.
  EXPECT_NE(primary_hits.prim[15 * 40 + 20], kInvalidPrim);
  const BBox bounds = mesh.Bounds();
  for (size_t i = 0; i < sets.primary.size(); ++i) {
    const Ray p = sets.primary.Get(i);
    EXPECT_NEAR(Length(p.direction), 1.0f, 1e-5f);
    EXPECT_LT(p.tnear, p.tfar);
    if (primary_hits.prim[i] == kInvalidPrim) {
      EXPECT_FALSE(IsValidRay(sets.shadow, i));
      EXPECT_FALSE(IsValidRay(sets.diffuse, i));
      continue;
    }
    const Vec3 hit = p.origin + p.direction * primary_hits.t[i];
    const Ray s = sets.shadow.Get(i);
    EXPECT_EQ(s.tnear, 0.0f);
    EXPECT_NEAR(Length(s.direction), 1.0f, 1e-5f);
    // It leaves from (near) the hit point and ends at the light, outside the bounds.
    EXPECT_LT(Length(s.origin - hit), 1e-3f);
    EXPECT_NEAR(Length(s.origin + s.direction * s.tfar - sets.setup.light), 0.0f, 1e-4f);
    EXPECT_GT(sets.setup.light.y, bounds.max.y);
    const Ray d = sets.diffuse.Get(i);
    EXPECT_TRUE(std::isinf(d.tfar));
    EXPECT_LT(Length(d.origin - hit), 1e-3f);
    // Into the hemisphere the camera sees: against the primary ray across the surface.
    const uint32_t t = primary_hits.prim[i];
    const Vec3 p0 = mesh.Position(mesh.i0[t]), p1 = mesh.Position(mesh.i1[t]), p2 = mesh.Position(mesh.i2[t]);
    const Vec3 n = Normalize(Cross(p1 - p0, p2 - p0));
    EXPECT_LT(Dot(n, p.direction) * Dot(n, d.direction), 0.0f) << i;
  }
  // The batched helpers agree with one big call.
  HitBatch whole;
  accel.Intersect(sets.primary, &whole);
  EXPECT_EQ(whole.prim, primary_hits.prim);
  EXPECT_EQ(whole.t, primary_hits.t);
  std::vector<uint8_t> occluded_batched, occluded_whole;
  OccludedInBatches(accel, sets.shadow, &occluded_batched, TraceKernel::kAuto, 100);
  accel.Occluded(sets.shadow, &occluded_whole);
  EXPECT_EQ(occluded_batched, occluded_whole);
}

}  // namespace
}  // namespace lanes
