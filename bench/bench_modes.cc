// lanes_bench's two non-benchmark modes: --quick (checks only) and --simd-table (the SIMD
// width comparison with Embree ratios, the figures `lanes bench-simd` cannot have).
#include "bench/bench_modes.h"

#include <oneapi/tbb/global_control.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <optional>

#include "core/error.h"
#include "geometry/mesh_file.h"
#include "harness/blob_mesh.h"
#include "harness/ray_sets.h"
#include "harness/simd_table.h"

namespace lanes::bench {
namespace {

constexpr RayKind kKinds[] = {RayKind::kPrimary, RayKind::kShadow, RayKind::kDiffuse};

[[noreturn]] void UsageFail(const std::string& message) {
  std::fprintf(stderr,
               "lanes_bench: %s\nusage: lanes_bench --simd-table [MESH.obj] [--threads N] [--out-dir DIR] [--width W]\n"
               "                   [--height H] [--bvh-width 2|4|8|16] [--triangles N] [--min-time SECONDS]\n",
               message.c_str());
  std::exit(2);
}

long ParseNumber(const std::string& option, const std::string& text, long lo, long hi) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < lo || v > hi)
    UsageFail(option + " must be a whole number from " + std::to_string(lo) + " to " + std::to_string(hi));
  return v;
}

}  // namespace

int RunQuickMode() {
  int configurations = 0;
  std::vector<std::string> failures = RunQuickChecks(QuickCheckOptions{}, &configurations);
  std::printf("lanes: %d configurations (kernel x BVH width x SIMD target x ray kind) checked against brute force\n",
              configurations);
#if defined(LANES_HAVE_EMBREE)
  try {
    const MeshSoA mesh = GenerateBlobMesh(QuickCheckOptions{}.triangles);
    const MeshSoA* list[] = {&mesh};
    const Accel accel = Accel::Build(list);
    const RaySets sets = MakeRaySets(mesh, accel, QuickCheckOptions{}.width, QuickCheckOptions{}.height);
    EmbreeDevice device;
    EmbreeScene scene(device, mesh);
    scene.Commit();
    int embree_checks = 0;
    for (RayKind kind : kKinds) {
      const TraceWork work = PrepareTraceWork(sets.Get(kind), kind, 256);
      const ReferenceSubset reference = ComputeReference(mesh, work, work.rays);
      for (int packet : kEmbreeWidths) {
        TraceResults results;
        EmbreeTracePass(scene, work, packet, &results);
        const CheckResult check = CheckHits(
            reference, work.occlusion(),
            [&](size_t ray, float* t, uint32_t* prim) { ResultOf(work, results, ray, t, prim); }, kEmbreeTolerance);
        ++embree_checks;
        if (!check.ok)
          failures.push_back("Embree " + EmbreeCallName(packet, work.occlusion()) + " on " + RayKindName(kind) +
                             " rays: " + check.message);
        else if (check.mismatches > 0)
          std::printf("note: Embree %s on %s rays: %s (within tolerance)\n", EmbreeCallName(packet, work.occlusion()).c_str(),
                      RayKindName(kind), check.message.c_str());
      }
    }
    std::printf("embree: %d configurations (%s) checked against brute force\n", embree_checks, device.Describe().c_str());
  } catch (const std::exception& e) {
    failures.push_back(std::string("Embree: ") + e.what());
  }
#endif
  for (const std::string& f : failures) std::printf("FAIL %s\n", f.c_str());
  std::printf("%s\n", failures.empty() ? "all checks passed" : "checks FAILED");
  return failures.empty() ? 0 : 1;
}

int RunSimdTableMode(const std::vector<std::string>& args) {
  std::string mesh_path, out_dir = ".";
  int threads = 0;
  uint64_t triangles = 1000000;
  SimdTableOptions options;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) UsageFail(a + " needs a value");
      return args[++i];
    };
    if (a == "--threads") threads = int(ParseNumber(a, value(), 1, 4096));
    else if (a == "--out-dir") out_dir = value();
    else if (a == "--width") options.width = int(ParseNumber(a, value(), 1, 8192));
    else if (a == "--height") options.height = int(ParseNumber(a, value(), 1, 8192));
    else if (a == "--triangles") triangles = uint64_t(ParseNumber(a, value(), 12, 50000000));
    else if (a == "--min-time") {
      const std::string v = value();
      char* end = nullptr;
      options.timing.min_seconds = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(options.timing.min_seconds >= 0 && options.timing.min_seconds <= 600))
        UsageFail("--min-time must be a number of seconds from 0 to 600");
    }
    else if (a == "--bvh-width") {
      options.bvh_width = int(ParseNumber(a, value(), 2, 16));
      if (options.bvh_width & (options.bvh_width - 1)) UsageFail("--bvh-width must be 2, 4, 8 or 16");
    } else if (!a.empty() && a[0] == '-') UsageFail("unknown option '" + a + "'");
    else if (mesh_path.empty()) mesh_path = a;
    else UsageFail("more than one mesh given");
  }
  try {
    std::optional<tbb::global_control> limit;
    if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, size_t(threads));
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (!std::filesystem::is_directory(out_dir)) throw Error(SourceLocation{out_dir}, "cannot create output directory");
    const MeshSoA mesh = mesh_path.empty() ? GenerateBlobMesh(triangles) : LoadMeshFile(mesh_path);
    options.progress = [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); };
    std::fprintf(stderr, "simd-table: %s, %zu triangles\n", mesh.name.c_str(), mesh.TriangleCount());
    const SimdBench bench = PrepareSimdBench(mesh, options);
    SimdTable table = MeasureSimdTable(bench, options);
    if (!mesh_path.empty()) table.mesh = std::filesystem::path(mesh_path).filename().string();
#if defined(LANES_HAVE_EMBREE)
    EmbreeDevice device;
    EmbreeScene scene(device, mesh);
    const double commit_ms = scene.Commit();
    double mrays[3][4];
    for (RayKind kind : kKinds) {
      const TraceWork& work = bench.work[int(kind)];
      for (int i = 0; i < 4; ++i) {
        TraceResults results;
        EmbreeTracePass(scene, work, kEmbreeWidths[i], &results);
        const CheckResult check = CheckHits(
            bench.reference[int(kind)], work.occlusion(),
            [&](size_t ray, float* t, uint32_t* prim) { ResultOf(work, results, ray, t, prim); }, kEmbreeTolerance);
        if (!check.ok) throw Error("Embree " + EmbreeCallName(kEmbreeWidths[i], work.occlusion()) + ": " + check.message);
        mrays[int(kind)][i] =
            TimePasses([&] { EmbreeTracePass(scene, work, kEmbreeWidths[i], &results); }, work.rays, options.timing)
                .mrays_per_s;
        std::fprintf(stderr, "  embree  %-8s %-14s %8.2f Mrays/s\n", RayKindName(kind),
                     EmbreeCallName(kEmbreeWidths[i], work.occlusion()).c_str(), mrays[int(kind)][i]);
      }
    }
    for (SimdTableRow& row : table.rows) {
      row.embree_mrays_per_s = EmbreePeer(row.kernel, mrays[int(row.kind)]);
      row.vs_embree = row.embree_mrays_per_s > 0 ? row.mrays_per_s / row.embree_mrays_per_s : 0.0;
    }
    char note[160];
    std::snprintf(note, sizeof note, "%s, RTC_BUILD_QUALITY_MEDIUM, default scene flags, commit %.1f ms",
                  device.Describe().c_str(), commit_ms);
    table.embree_notes = {note, EmbreePeerRule()};
#else
    table.embree_notes = {"lanes_bench was built without Embree (libembree-dev not found): no ratios"};
#endif
    const std::string csv = (std::filesystem::path(out_dir) / "simd.csv").string();
    WriteSimdCsv(csv, table);
    std::printf("%s", FormatSimdTable(table).c_str());
    std::printf("output   %s\n", csv.c_str());
    std::printf("chart    %s\n", SimdPlotCommand(csv, table).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lanes_bench: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace lanes::bench
