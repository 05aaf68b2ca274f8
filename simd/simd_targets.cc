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

std::vector<SimdTarget> CompiledSimdTargets() {
  std::vector<SimdTarget> out;
  const int64_t supported = hwy::SupportedTargets();
  for (int64_t t : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(t);
    out.push_back({hwy::TargetName(t), HWY_DYNAMIC_DISPATCH(FloatLanes)(), (supported & t) != 0});
  }
  hwy::SetSupportedTargetsForTest(0);
  return out;
}

SimdTarget ActiveSimdTarget() {
  const int64_t supported = hwy::SupportedTargets();
  const int64_t best = supported & -supported;  // lowest bit is the best target
  return {hwy::TargetName(best), HWY_DYNAMIC_DISPATCH(FloatLanes)(), true};
}

}  // namespace lanes
#endif  // HWY_ONCE
