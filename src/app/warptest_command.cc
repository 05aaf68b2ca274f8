// `lanes warptest`: a χ² test of one warp's samples against its density (Nori's warptest,
// without the window), for checking a warp from the command line or a script.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "app/commands.h"
#include "app/json_writer.h"
#include "harness/sampling_chi2.h"

namespace lanes {
namespace {

struct WarptestArgs {
  WarpKind warp = WarpKind::kSquare, pdf = WarpKind::kSquare;
  bool have_warp = false, have_pdf = false;
  WarpParams params;
  SamplingChi2Options options;
  bool json = false;
};

std::string WarpList() {
  std::string s;
  for (const std::string& n : WarpKindNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

WarpKind ParseWarpArg(const std::string& what, const std::string& text) {
  WarpKind kind;
  if (!ParseWarpKind(text, &kind)) throw UsageError{what + " '" + text + "' is not a warp (expected " + WarpList() + ")"};
  return kind;
}

/// A finite number in [lo, hi] (open at lo when lo_open).
double ParseNumberArg(const std::string& option, const std::string& text, double lo, double hi, bool lo_open) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  const bool in_range = lo_open ? v > lo : v >= lo;
  if (text.empty() || end != text.c_str() + text.size() || errno != 0 || !std::isfinite(v) || !in_range || v > hi) {
    char range[96];
    std::snprintf(range, sizeof range, "%s%g, %g]", lo_open ? "(" : "[", lo, hi);
    throw UsageError{option + " must be a number in " + range + " (got '" + text + "')"};
  }
  return v;
}

WarptestArgs ParseWarptestArgs(const std::vector<std::string>& args) {
  WarptestArgs r;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--alpha") {
      r.params.alpha = float(ParseNumberArg(a, TakeArgValue(args, i), 0, 4, true));
    } else if (a == "--kd") {
      r.params.kd = float(ParseNumberArg(a, TakeArgValue(args, i), 0, 1, false));
    } else if (a == "--theta") {
      // Below 90: the incidence-dependent warps are defined for wi above the surface.
      r.params.theta_deg = float(ParseNumberArg(a, TakeArgValue(args, i), 0, 89.9, false));
    } else if (a == "--pdf") {
      r.pdf = ParseWarpArg(a, TakeArgValue(args, i));
      r.have_pdf = true;
    } else if (a == "--samples") {
      r.options.sample_count = uint64_t(ParseIntegerOption(a, TakeArgValue(args, i), 100, int64_t(1) << 32));
    } else if (a == "--resolution") {
      r.options.resolution = int(ParseIntegerOption(a, TakeArgValue(args, i), 1, 200));
    } else if (a == "--seed") {
      r.options.seed = ParseSeedOption(a, TakeArgValue(args, i));
    } else if (a == "--level") {
      r.options.level = ParseNumberArg(a, TakeArgValue(args, i), 0, 0.5, true);
    } else if (a == "--json") {
      r.json = true;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError{"unknown option '" + a + "'"};
    } else if (!r.have_warp) {
      r.warp = ParseWarpArg("warp", a);
      r.have_warp = true;
    } else {
      throw UsageError{"more than one warp given ('" + std::string(WarpKindName(r.warp)) + "' and '" + a + "')"};
    }
  }
  if (!r.have_warp) throw UsageError{"no warp given (expected " + WarpList() + ")"};
  if (!r.have_pdf) r.pdf = r.warp;
  if (IsPlanarWarp(r.warp) != IsPlanarWarp(r.pdf))
    throw UsageError{std::string("--pdf ") + WarpKindName(r.pdf) + " is a " + (IsPlanarWarp(r.pdf) ? "planar" : "directional") +
                     " density but " + WarpKindName(r.warp) + " is not"};
  return r;
}

}  // namespace

int RunWarptestCommand(const std::vector<std::string>& argv_rest) {
  const WarptestArgs args = ParseWarptestArgs(argv_rest);
  const Chi2Result r = Chi2TestWarp(args.warp, args.pdf, args.params, args.options);
  const int cells = IsPlanarWarp(args.warp) ? 4 * args.options.resolution * args.options.resolution
                                            : 2 * args.options.resolution * args.options.resolution;
  const uint64_t samples = SamplingChi2SampleCount(args.options, cells);
  if (args.json) {
    JsonObject json;
    json.Add("warp", WarpKindName(args.warp));
    json.Add("pdf", WarpKindName(args.pdf));
    json.Add("alpha", double(args.params.alpha));
    json.Add("kd", double(args.params.kd));
    json.Add("theta", double(args.params.theta_deg));
    json.Add("samples", samples);
    json.Add("cells", cells);
    json.Add("seed", args.options.seed);
    json.Add("chi2", r.statistic);
    json.Add("dof", r.dof);
    json.Add("p_value", r.p_value);
    json.Add("level", r.level);
    json.Add("result", r.passed ? "pass" : "fail");
    std::printf("%s\n", json.ToString().c_str());
  } else {
    std::printf("warp     %s", WarpKindName(args.warp));
    if (args.pdf != args.warp) std::printf(" against the density of %s", WarpKindName(args.pdf));
    std::printf(" (alpha %g, kd %g, theta %g)\n", args.params.alpha, args.params.kd, args.params.theta_deg);
    std::printf("samples  %llu into %d cells, seed %llu\n", (unsigned long long)samples, cells,
                (unsigned long long)args.options.seed);
    std::printf("%s\n", r.Summary().c_str());
  }
  return r.passed ? 0 : 1;
}

}  // namespace lanes
