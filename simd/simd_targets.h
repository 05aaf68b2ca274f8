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
/// The target dynamic dispatch picks on this CPU now.
SimdTarget ActiveSimdTarget();

}  // namespace lanes
