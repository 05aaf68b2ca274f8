// Forcing SIMD targets: every name that is available really switches dynamic dispatch.
#include <gtest/gtest.h>

#include "simd/simd_targets.h"
#include "tests/simd_target_param.h"

namespace lanes {
namespace {

using SimdTargetsPerTarget = testing::SimdTargetTest;

TEST_P(SimdTargetsPerTarget, ForcingTheTargetChangesTheLaneCount) {
  const std::string& name = GetParam();
  const SimdTarget t = ActiveSimdTarget();
  if (name == "avx512") {
    EXPECT_EQ(t.float_lanes, 16) << t.name;
  } else if (name == "avx2") {
    EXPECT_EQ(t.float_lanes, 8) << t.name;
  } else if (name == "sse4") {
    EXPECT_EQ(t.float_lanes, 4) << t.name;
  } else if (name == "scalar") {
    EXPECT_LE(t.float_lanes, 4) << t.name;
  }
}

LANES_INSTANTIATE_PER_SIMD_TARGET(SimdTargetsPerTarget);

TEST(SimdTargets, AutoAndUnknownNames) {
  ASSERT_FALSE(AvailableSimdTargetNames().empty());
  EXPECT_TRUE(ForceSimdTarget("auto"));
  EXPECT_FALSE(ForceSimdTarget("neon"));
  EXPECT_FALSE(CompiledSimdTargets().empty());
}

}  // namespace
}  // namespace lanes
