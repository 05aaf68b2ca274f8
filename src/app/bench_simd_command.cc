// `lanes bench-simd`: the SIMD width comparison (every available target, ray kind and
// kernel), printed as a table and saved as simd.csv; tools/plot_simd.py draws the chart from
// that CSV (its header says why it is a separate step). Ratios to Embree need Embree, which
// only lanes_bench links (`lanes_bench --simd-table` prints the same table with them).
#include <cstdio>
#include <filesystem>
#include <optional>

#include "app/commands.h"
#include "core/error.h"
#include "core/timer.h"
#include "geometry/mesh_file.h"
#include "harness/blob_mesh.h"
#include "harness/simd_table.h"

namespace lanes {
namespace {

struct BenchSimdArgs {
  std::string mesh;
  std::string out_dir = ".";
  int threads = 0;
  uint64_t triangles = 1000000;
  SimdTableOptions table;
};

BenchSimdArgs ParseBenchSimdArgs(const std::vector<std::string>& args) {
  BenchSimdArgs r;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--threads") r.threads = int(ParseIntegerOption(a, TakeArgValue(args, i), 1, 4096));
    else if (a == "--out-dir") r.out_dir = TakeArgValue(args, i);
    else if (a == "--width") r.table.width = int(ParseIntegerOption(a, TakeArgValue(args, i), 1, 8192));
    else if (a == "--height") r.table.height = int(ParseIntegerOption(a, TakeArgValue(args, i), 1, 8192));
    else if (a == "--bvh-width") r.table.bvh_width = ParseBvhWidthOption(a, TakeArgValue(args, i));
    else if (a == "--triangles") r.triangles = uint64_t(ParseIntegerOption(a, TakeArgValue(args, i), 12, 50000000));
    else if (a == "--min-time") r.table.timing.min_seconds = ParseSecondsOption(a, TakeArgValue(args, i));
    else if (!a.empty() && a[0] == '-') throw UsageError{"unknown option '" + a + "'"};
    else if (r.mesh.empty()) r.mesh = a;
    else throw UsageError{"more than one mesh given ('" + r.mesh + "' and '" + a + "')"};
  }
  if (r.out_dir.empty()) throw UsageError{"--out-dir needs a directory"};
  return r;
}

}  // namespace

int RunBenchSimdCommand(const std::vector<std::string>& argv_rest) {
  BenchSimdArgs args = ParseBenchSimdArgs(argv_rest);
  auto thread_limit = LimitThreadCount(args.threads);
  std::error_code ec;
  std::filesystem::create_directories(args.out_dir, ec);
  if (ec || !std::filesystem::is_directory(args.out_dir))
    throw Error(SourceLocation{args.out_dir}, "cannot create output directory");

  Timer timer;
  const MeshSoA mesh = args.mesh.empty() ? GenerateBlobMesh(args.triangles) : LoadMeshFile(args.mesh);
  std::fprintf(stderr, "bench-simd: %s, %zu triangles, preparing rays and references...\n", mesh.name.c_str(),
               mesh.TriangleCount());
  args.table.progress = [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); };
  const SimdBench bench = PrepareSimdBench(mesh, args.table);
  SimdTable table = MeasureSimdTable(bench, args.table);
  if (!args.mesh.empty()) table.mesh = std::filesystem::path(args.mesh).filename().string();

  const std::string csv = (std::filesystem::path(args.out_dir) / "simd.csv").string();
  WriteSimdCsv(csv, table);
  std::printf("%s", FormatSimdTable(table).c_str());
  std::printf("Embree ratios: run lanes_bench --simd-table (the lanes binary does not link Embree)\n");
  std::printf("output   %s (%.1f s)\n", csv.c_str(), timer.Milliseconds() * 1e-3);
  std::printf("chart    %s\n", SimdPlotCommand(csv, table).c_str());
  return 0;
}

}  // namespace lanes
