#include "simd/simd_targets.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/simd_targets.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {

int FloatLanes() { return int(hwy::HWY_NAMESPACE::Lanes(hwy::HWY_NAMESPACE::ScalableTag<float>())); }

}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <hwy/targets.h>

namespace lanes {

HWY_EXPORT(FloatLanes);

namespace {
int64_t g_forced_target = 0;  // 0: Highway's own choice
}  // namespace

std::vector<SimdTarget> CompiledSimdTargets() {
  std::vector<SimdTarget> out;
  const int64_t supported = hwy::SupportedTargets();
  for (int64_t t : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(t);
    out.push_back({hwy::TargetName(t), HWY_DYNAMIC_DISPATCH(FloatLanes)(), (supported & t) != 0});
  }
  hwy::SetSupportedTargetsForTest(g_forced_target);
  return out;
}

namespace {

int64_t CompiledAndSupported() { return hwy::SupportedTargets() & (HWY_TARGETS | HWY_STATIC_TARGET); }

/// The Highway target a ForceSimdTarget name means here, or 0.
int64_t TargetForName(const std::string& name) {
  int64_t available = 0;
  for (int64_t t : hwy::SupportedAndGeneratedTargets()) available |= t;
  auto best_of = [&](int64_t mask) {
    const int64_t m = mask & available;
    return m & -m;  // Highway orders targets best first: the lowest bit wins
  };
  if (name == "avx512") return best_of(HWY_AVX3_DL | HWY_AVX3);
  if (name == "avx2") return best_of(HWY_AVX2);
  if (name == "sse4") return best_of(HWY_SSE4);
  if (name == "scalar") {
    const int64_t scalar = best_of(HWY_SCALAR);
    return scalar ? scalar : best_of(HWY_EMU128);
  }
  return 0;
}

}  // namespace

SimdTarget ActiveSimdTarget() {
  const int64_t usable = CompiledAndSupported();
  const int64_t best = usable & -usable;
  return {hwy::TargetName(best), HWY_DYNAMIC_DISPATCH(FloatLanes)(), true};
}

bool ForceSimdTarget(const std::string& name) {
  int64_t target = 0;
  if (name != "auto") {
    hwy::SetSupportedTargetsForTest(0);  // look the name up among all targets, not the forced one
    target = TargetForName(name);
    if (target == 0) {
      hwy::SetSupportedTargetsForTest(g_forced_target);
      return false;
    }
  }
  g_forced_target = target;
  hwy::SetSupportedTargetsForTest(target);
  return true;
}

std::vector<std::string> AvailableSimdTargetNames() {
  std::vector<std::string> names;
  hwy::SetSupportedTargetsForTest(0);
  for (const char* n : {"avx512", "avx2", "sse4", "scalar"})
    if (TargetForName(n) != 0) names.push_back(n);
  hwy::SetSupportedTargetsForTest(g_forced_target);
  return names;
}

}  // namespace lanes
#endif  // HWY_ONCE
