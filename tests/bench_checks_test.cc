// The benchmarks' own machinery, run small so `make test` covers it: the generated meshes,
// the check every benchmark does before timing (every kernel x BVH width x SIMD target x ray
// kind against brute force), the median timer, the SIMD table with its CSV, the script that
// draws the CSV, and `lanes bench-simd` end to end.
#include "harness/blob_mesh.h"
#include "harness/bench_timer.h"
#include "harness/kernel_checks.h"
#include "harness/ray_sets.h"
#include "harness/simd_table.h"
#include "harness/trace_work.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "simd/simd_targets.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::RunLanesBinary;
using testing::TempDir;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(BenchMesh, TriangleCountsNearTheTarget) {
  for (uint64_t target : {10000ull, 100000ull}) {
    const MeshSoA mesh = GenerateBlobMesh(target);
    EXPECT_NEAR(double(mesh.TriangleCount()), double(target), 0.02 * double(target));
    EXPECT_EQ(mesh.source_triangle.size(), mesh.TriangleCount());
    EXPECT_EQ(mesh.name, "blob-" + ShortCount(target));
  }
  EXPECT_EQ(ShortCount(4000000), "4M");
  EXPECT_EQ(ShortCount(10000), "10k");
  EXPECT_EQ(ShortCount(1234), "1234");
}

TEST(BenchMesh, ClosedConsistentlyWoundAndDeterministic) {
  const MeshSoA mesh = GenerateBlobMesh(3000);
  // Watertight with shared vertices: every directed edge appears once and its reverse once.
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
    const uint32_t v[3] = {mesh.i0[t], mesh.i1[t], mesh.i2[t]};
    for (int k = 0; k < 3; ++k) ++edges[{v[k], v[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : edges) {
    ASSERT_EQ(count, 1);
    ASSERT_EQ(edges.count({edge.second, edge.first}), 1u);
  }
  // Euler characteristic of a sphere.
  EXPECT_EQ(int64_t(mesh.VertexCount()) - int64_t(edges.size() / 2) + int64_t(mesh.TriangleCount()), 2);
  // Outward winding: normals point away from the centre (the surface is star-shaped).
  for (size_t t = 0; t < mesh.TriangleCount(); t += 7) {
    const Vec3 a = mesh.Position(mesh.i0[t]), b = mesh.Position(mesh.i1[t]), c = mesh.Position(mesh.i2[t]);
    EXPECT_GT(Dot(Cross(b - a, c - a), a + b + c), 0.0f) << t;
  }
  const MeshSoA again = GenerateBlobMesh(3000);
  EXPECT_EQ(again.px, mesh.px);
  EXPECT_EQ(again.i2, mesh.i2);
  EXPECT_NE(GenerateBlobMesh(3000, 8).px, mesh.px);
}

TEST(BenchChecks, EveryKernelWidthAndTargetAgreesWithBruteForce) {
  const std::string auto_target = ActiveSimdTarget().name;
  int configurations = 0;
  const std::vector<std::string> failures = RunQuickChecks(QuickCheckOptions{}, &configurations);
  for (const std::string& f : failures) ADD_FAILURE() << f;
  EXPECT_EQ(configurations, 4 * int(AvailableSimdTargetNames().size()) * 3 * 6);
  EXPECT_EQ(ActiveSimdTarget().name, auto_target);  // dispatch is left on auto
}

TEST(BenchChecks, DetectsAWrongAnswer) {
  const MeshSoA mesh = GenerateBlobMesh(2000);
  const MeshSoA* meshes[] = {&mesh};
  const Accel accel = Accel::Build(meshes);
  const RaySets sets = MakeRaySets(mesh, accel, 24, 24);
  for (RayKind kind : {RayKind::kPrimary, RayKind::kShadow}) {
    const TraceWork work = PrepareTraceWork(sets.Get(kind), kind, 50);
    ASSERT_GT(work.batches.size(), 2u);
    const ReferenceSubset reference = ComputeReference(mesh, work, 40);
    ASSERT_EQ(reference.rays.size(), 40u);
    TraceResults results;
    TracePass(accel, work, TraceKernel::kAuto, &results);
    EXPECT_TRUE(CheckTrace(work, results, reference).ok);
    // Corrupt one checked ray's answer.
    const size_t ray = reference.rays[7];
    if (kind == RayKind::kShadow) {
      uint8_t& flag = results.occluded[ray / work.batch_size][ray % work.batch_size];
      flag = flag ? 0 : 1;
    } else {
      HitBatch& h = results.hits[ray / work.batch_size];
      h.prim[ray % work.batch_size] = h.prim[ray % work.batch_size] == kInvalidPrim ? 0 : kInvalidPrim;
    }
    const CheckResult check = CheckTrace(work, results, reference);
    EXPECT_FALSE(check.ok);
    EXPECT_EQ(check.mismatches, 1u);
    EXPECT_NE(check.message.find("ray " + std::to_string(ray)), std::string::npos) << check.message;
  }
}

TEST(BenchChecks, TiesAndToleranceInCheckHits) {
  ReferenceSubset ref;
  ref.rays = {0, 1, 2, 3};
  ref.t = {1.0f, 2.0f, std::numeric_limits<float>::infinity(), 4.0f};
  ref.prim = {10, 20, kInvalidPrim, 40};
  const float t[4] = {1.0f, 2.0f * (1 + 1e-7f), std::numeric_limits<float>::infinity(), 4.5f};
  const uint32_t prim[4] = {10, 21, kInvalidPrim, 41};
  auto got = [&](size_t i, float* tt, uint32_t* pp) {
    *tt = t[i];
    *pp = prim[i];
  };
  const CheckResult strict = CheckHits(ref, false, got);
  EXPECT_EQ(strict.mismatches, 1u);  // ray 1 is a tie; ray 3 is a different hit
  EXPECT_FALSE(strict.ok);
  EXPECT_TRUE(CheckHits(ref, false, got, CheckTolerance{1e-5, 0.25}).ok);
}

TEST(BenchChecks, MedianTimerMeetsBothBounds) {
  int calls = 0;
  const TraceTiming t = TimePasses([&] { ++calls; std::this_thread::sleep_for(std::chrono::milliseconds(2)); }, 1000000,
                                   TimingOptions{0.02, 3});
  EXPECT_EQ(t.passes, calls);
  EXPECT_GE(t.passes, 3);
  EXPECT_GE(t.total_s, 0.02);
  EXPECT_LE(t.min_s, t.median_s);
  EXPECT_LE(t.median_s, t.max_s);
  EXPECT_NEAR(t.mrays_per_s, 1.0 / t.median_s, 1e-9);
  EXPECT_EQ(TimePasses([] {}, 1, TimingOptions{0.0, 5}).passes, 5);
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  for (char ch : line) {
    if (ch == ',') fields.emplace_back();
    else fields.back() += ch;
  }
  return fields;
}

TEST(BenchSimd, TableAndCsv) {
  TempDir dir;
  const MeshSoA mesh = GenerateBlobMesh(2000);
  SimdTableOptions options;
  options.width = 32;
  options.height = 24;
  options.bvh_width = 4;
  options.timing = TimingOptions{0.0, 3};
  int progress_lines = 0;
  options.progress = [&](const std::string&) { ++progress_lines; };
  const SimdBench bench = PrepareSimdBench(mesh, options);
  const SimdTable table = MeasureSimdTable(bench, options);
  const size_t targets = AvailableSimdTargetNames().size();
  ASSERT_EQ(table.rows.size(), targets * 3 * 5);
  EXPECT_EQ(progress_lines, int(table.rows.size()));
  for (const SimdTableRow& row : table.rows) {
    EXPECT_GT(row.mrays_per_s, 0.0);
    EXPECT_GT(row.speedup_vs_scalar, 0.0);
    EXPECT_GE(row.lanes, 1);
    if (row.target == "scalar") {
      EXPECT_DOUBLE_EQ(row.speedup_vs_scalar, 1.0);
    }
    if (row.target == "avx2") {
      EXPECT_EQ(row.lanes, 8);
    }
    EXPECT_TRUE(std::isnan(row.vs_embree));
  }
  const std::string text = FormatSimdTable(table);
  for (const char* s : {"primary", "shadow", "diffuse", "packet16", "hybrid", "scalar", "speed-up"})
    EXPECT_NE(text.find(s), std::string::npos) << s << " in\n" << text;
  EXPECT_EQ(text.find("Embree"), std::string::npos);

  WriteSimdCsv(dir.File("simd.csv"), table);
  const std::string csv = ReadText(dir.File("simd.csv"));
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "kind,target,hwy_target,lanes,kernel,mrays_per_s,speedup_vs_scalar,embree_mrays_per_s,vs_embree");
  EXPECT_EQ(size_t(std::count(csv.begin(), csv.end(), '\n')), table.rows.size() + 1);
  // Each line holds its row: names as the table has them, numbers that read back, and empty
  // Embree fields when there are no Embree figures.
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  for (const SimdTableRow& row : table.rows) {
    ASSERT_TRUE(std::getline(lines, line));
    const std::vector<std::string> f = SplitCsvLine(line);
    ASSERT_EQ(f.size(), 9u) << line;
    EXPECT_EQ(f[0], RayKindName(row.kind));
    EXPECT_EQ(f[1], row.target);
    EXPECT_EQ(f[2], row.target_name);
    EXPECT_EQ(f[3], std::to_string(row.lanes));
    EXPECT_EQ(f[4], TraceKernelName(row.kernel));
    EXPECT_NEAR(std::stod(f[5]), row.mrays_per_s, 1e-4) << line;
    EXPECT_NEAR(std::stod(f[6]), row.speedup_vs_scalar, 1e-4) << line;
    EXPECT_EQ(f[7], "");
    EXPECT_EQ(f[8], "");
  }
  EXPECT_FALSE(std::getline(lines, line));
  EXPECT_THROW(WriteSimdCsv(dir.File("no/dir/simd.csv"), table), Error);
  const std::string command = SimdPlotCommand(dir.File("simd.csv"), table);
  EXPECT_NE(command.find("tools/plot_simd.py '" + dir.File("simd.csv") + "'"), std::string::npos) << command;
  EXPECT_NE(command.find(mesh.name), std::string::npos) << command;
}

/// A made-up table with Embree figures: targets avx2 (8 lanes, 10 Mrays/s) and scalar.
SimdTable TableWithEmbree() {
  SimdTable table;
  table.mesh = "m";
  for (const char* target : {"avx2", "scalar"})
    for (RayKind kind : {RayKind::kPrimary, RayKind::kShadow, RayKind::kDiffuse})
      for (TraceKernel kernel : AllTraceKernels(false)) {
        SimdTableRow row;
        row.target = target;
        row.target_name = target;
        row.lanes = target == std::string("avx2") ? 8 : 1;
        row.kind = kind;
        row.kernel = kernel;
        row.mrays_per_s = 10;
        row.embree_mrays_per_s = 20;
        row.vs_embree = 0.5;
        table.rows.push_back(row);
      }
  return table;
}

TEST(BenchSimd, EmbreeColumnsWhenFilledIn) {
  SimdTable table = TableWithEmbree();
  table.embree_notes = {"single: rtcIntersect1"};
  const std::string text = FormatSimdTable(table);
  EXPECT_NE(text.find("lanes / Embree"), std::string::npos) << text;
  EXPECT_NE(text.find("0.50x"), std::string::npos) << text;
  EXPECT_NE(text.find("rtcIntersect1"), std::string::npos) << text;
}

// The chart is drawn by tools/plot_simd.py with Debian's matplotlib; PYTHON overrides the
// interpreter. Skipped where matplotlib is missing, as on a machine without python3-matplotlib.
TEST(BenchSimd, PlotScriptDrawsPngAndSvg) {
  const char* env = std::getenv("PYTHON");
  const std::string python = env != nullptr && *env != '\0' ? env : "/usr/bin/python3";
  if (std::system(("'" + python + "' -c 'import matplotlib' >/dev/null 2>&1").c_str()) != 0)
    GTEST_SKIP() << python << " has no matplotlib";
  const SimdTable table = TableWithEmbree();
  TempDir dir;
  WriteSimdCsv(dir.File("simd.csv"), table);
  const std::string command = "'" + python + "' '" LANES_SOURCE_DIR "/tools/plot_simd.py' '" + dir.File("simd.csv") +
                              "' --out '" + dir.File("chart") + "' >/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  EXPECT_EQ(ReadText(dir.File("chart.png")).substr(1, 3), "PNG");
  EXPECT_NE(ReadText(dir.File("chart.svg")).find("<svg"), std::string::npos);
}

TEST(BenchSimd, CommandWritesTableAndCsv) {
  TempDir dir;
  const auto r = RunLanesBinary("bench-simd --triangles 1500 --width 24 --height 16 --min-time 0 --threads 2 --out-dir '" +
                                dir.File("out") + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("speed-up over scalar"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("lanes_bench --simd-table"), std::string::npos) << r.output;
  const std::string csv = ReadText(dir.File("out/simd.csv"));
  EXPECT_EQ(size_t(std::count(csv.begin(), csv.end(), '\n')), AvailableSimdTargetNames().size() * 15 + 1) << csv;
  EXPECT_NE(r.output.find("tools/plot_simd.py"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.File("out/simd.png")));
}

}  // namespace
}  // namespace lanes
