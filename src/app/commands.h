#pragma once
// The ray-set subcommands (`lanes rays`, `lanes trace`, `lanes bench-simd`), `lanes warptest`, and the small
// option helpers they share with cli.cc's `bvh`. Each Run* takes the arguments after the
// subcommand, returns the exit status, and throws UsageError (exit 2) or Error (exit 1).

#include <tbb/global_control.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "app/arguments.h"
#include "simd/simd_targets.h"

namespace lanes {

/// lanes rays MESH --kind primary|shadow|diffuse [--width W] [--height H] [--seed N]
///            [--threads N] -o FILE.rays
int RunRaysCommand(const std::vector<std::string>& args);
/// lanes trace MESH RAYS [--kernel K] [--bvh-width W] [--simd S] [--threads N]
///             [--min-time S] [-o HITS] [--json]
int RunTraceCommand(const std::vector<std::string>& args);
/// lanes bench-simd [MESH] [--threads N] [--out-dir DIR] [--width W] [--height H]
///                  [--bvh-width W] [--triangles N] [--min-time S]
int RunBenchSimdCommand(const std::vector<std::string>& args);

/// lanes render SCENE.xml [options]: renders the scene to EXR and PNG (exit 130 when interrupted).
int RunRenderCommand(const std::vector<std::string>& args);

/// lanes merge OUT.exr PART.exr... [--quiet]: assembles crops of one render into the frame
/// (OUT.exr and OUT.png); exit 1, nothing written, when the parts do not fit together.
int RunMergeCommand(const std::vector<std::string>& args);

/// lanes warptest WARP [--alpha A] [--kd K] [--theta DEG] [--pdf WARP] [--samples N]
///                [--resolution R] [--seed S] [--level L] [--json]
/// Exit status 0 when the χ² test passes, 1 when it fails.
int RunWarptestCommand(const std::vector<std::string>& args);

/// The value after option args[i], advancing i; UsageError when there is none.
inline std::string TakeArgValue(const std::vector<std::string>& args, size_t& i) {
  if (i + 1 >= args.size()) throw UsageError{args[i] + " needs a value"};
  return args[++i];
}

/// --bvh-width: 2, 4, 8 or 16.
inline int ParseBvhWidthOption(const std::string& option, const std::string& text) {
  const int width = int(ParseIntegerOption(option, text, 2, 16));
  if (width != 2 && width != 4 && width != 8 && width != 16)
    throw UsageError{option + " must be 2, 4, 8 or 16 (got " + text + ")"};
  return width;
}

/// --kernel: a TraceKernel name.
inline TraceKernel ParseKernelOption(const std::string& option, const std::string& text) {
  TraceKernel kernel;
  if (!ParseTraceKernel(text, &kernel))
    throw UsageError{option + " must be single, packet4, packet8, packet16, hybrid or auto (got '" + text + "')"};
  return kernel;
}

/// --min-time: seconds in [0, 600].
inline double ParseSecondsOption(const std::string& option, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno != 0 || !std::isfinite(v) || v < 0 || v > 600)
    throw UsageError{option + " must be a number of seconds from 0 to 600 (got '" + text + "')"};
  return v;
}

/// --simd: forces dispatch to one target for the rest of the process. An unknown name, or one
/// this binary or CPU cannot run, is a usage error that lists what would work.
inline void ApplySimdOption(const std::string& option, const std::string& name) {
  if (ForceSimdTarget(name)) return;
  std::string available = "auto";
  for (const std::string& n : AvailableSimdTargetNames()) available += ", " + n;
  const bool known = name == "scalar" || name == "sse4" || name == "avx2" || name == "avx512";
  throw UsageError{option + " '" + name + "' " + (known ? "is not available on this machine" : "is not a SIMD target") +
                   " (available: " + available + ")"};
}

/// --threads: a oneTBB limit for the scope of the returned object (none for 0).
inline std::optional<tbb::global_control> LimitThreadCount(int threads) {
  if (threads <= 0) return std::nullopt;
  return std::optional<tbb::global_control>(std::in_place, tbb::global_control::max_allowed_parallelism,
                                            size_t(threads));
}

/// The thread count oneTBB will use now.
inline int ActiveThreadCount() {
  return int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

}  // namespace lanes
