#pragma once
// Which SIMD targets this binary was compiled for and which the CPU runs. Plain C++: Highway
// types stay inside simd/.

#include <string>
#include <vector>

namespace lanes {

/// One compiled Highway target.
struct SimdTarget {
  std::string name;   ///< Highway's name, e.g. "AVX3", "AVX2", "SSE4", "EMU128"/"SCALAR"
  int float_lanes;    ///< 32-bit float lanes of a full vector on this target
  bool supported;     ///< the CPU can run it
};

/// All targets compiled into this binary, best first.
std::vector<SimdTarget> CompiledSimdTargets();
/// The target dynamic dispatch picks on this CPU now (after any ForceSimdTarget).
SimdTarget ActiveSimdTarget();

/// Restricts dynamic dispatch to one target: "scalar" (EMU128 or SCALAR), "sse4", "avx2",
/// "avx512" (AVX3 or better), or "auto" for the best the CPU runs. Returns false, changing
/// nothing, if the name is unknown or that target is not compiled in or not supported here.
/// Process-wide: call before tracing starts, not while threads trace.
bool ForceSimdTarget(const std::string& name);
/// The names ForceSimdTarget accepts that work on this machine, best first, "auto" excluded.
std::vector<std::string> AvailableSimdTargetNames();

}  // namespace lanes
