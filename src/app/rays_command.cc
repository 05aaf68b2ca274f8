// `lanes rays`: writes one of a mesh's benchmark ray sets (harness/ray_sets.h) as a .rays file.
#include <cstdio>

#include "app/commands.h"
#include "app/stats_report.h"
#include "core/timer.h"
#include "geometry/mesh_file.h"
#include "io/ray_file.h"
#include "harness/ray_sets.h"

namespace lanes {
namespace {

struct RaysArgs {
  std::string mesh, output;
  RayKind kind = RayKind::kPrimary;
  bool have_kind = false;
  int width = 1024, height = 1024, threads = 0;
  uint64_t seed = 1;
};

RaysArgs ParseRaysArgs(const std::vector<std::string>& args) {
  RaysArgs r;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--kind") {
      const std::string v = TakeArgValue(args, i);
      if (!ParseRayKind(v, &r.kind)) throw UsageError{"--kind must be primary, shadow or diffuse (got '" + v + "')"};
      r.have_kind = true;
    } else if (a == "--width") {
      r.width = int(ParseIntegerOption(a, TakeArgValue(args, i), 1, 16384));
    } else if (a == "--height") {
      r.height = int(ParseIntegerOption(a, TakeArgValue(args, i), 1, 16384));
    } else if (a == "--seed") {
      r.seed = ParseSeedOption(a, TakeArgValue(args, i));
    } else if (a == "--threads") {
      r.threads = int(ParseIntegerOption(a, TakeArgValue(args, i), 1, 4096));
    } else if (a == "-o" || a == "--output") {
      r.output = TakeArgValue(args, i);
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError{"unknown option '" + a + "'"};
    } else if (r.mesh.empty()) {
      r.mesh = a;
    } else {
      throw UsageError{"more than one mesh given ('" + r.mesh + "' and '" + a + "')"};
    }
  }
  if (r.mesh.empty()) throw UsageError{"no mesh file given"};
  if (!r.have_kind) throw UsageError{"--kind primary|shadow|diffuse is required"};
  if (r.output.empty()) throw UsageError{"-o FILE.rays is required"};
  return r;
}

}  // namespace

int RunRaysCommand(const std::vector<std::string>& argv_rest) {
  const RaysArgs args = ParseRaysArgs(argv_rest);
  auto thread_limit = LimitThreadCount(args.threads);
  Timer timer;
  const MeshSoA mesh = LoadMeshFile(args.mesh);
  RayFile file;
  file.kind = args.kind;
  file.width = uint32_t(args.width);
  file.height = uint32_t(args.height);
  if (args.kind == RayKind::kPrimary) {
    // Primary rays need no tree: they depend on the mesh's bounds only.
    file.rays = MakePrimaryRays(MakeRaySetup(mesh, args.width, args.height, args.seed).camera);
  } else {
    const MeshSoA* list[] = {&mesh};
    const Accel accel = Accel::Build(list);
    RaySets sets = MakeRaySets(mesh, accel, args.width, args.height, args.seed);
    file.rays = std::move(args.kind == RayKind::kShadow ? sets.shadow : sets.diffuse);
  }
  WriteRayFile(args.output, file);
  std::printf("mesh     %s (%s triangles)\n", args.mesh.c_str(), GroupDigits(mesh.TriangleCount()).c_str());
  std::printf("rays     %s, %dx%d = %s records, %s valid, seed %llu\n", RayKindName(args.kind), args.width,
              args.height, GroupDigits(file.rays.size()).c_str(), GroupDigits(CountValidRays(file.rays)).c_str(),
              (unsigned long long)args.seed);
  std::printf("output   %s (%.1f ms)\n", args.output.c_str(), timer.Milliseconds());
  return 0;
}

}  // namespace lanes
