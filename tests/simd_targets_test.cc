// Forcing SIMD targets: every name that is available really switches dynamic dispatch.
#include <gtest/gtest.h>

#include "simd/simd_targets.h"

namespace lanes {
namespace {

TEST(SimdTargets, ForcingEachAvailableTargetChangesTheLaneCount) {
  const std::vector<std::string> names = AvailableSimdTargetNames();
  ASSERT_FALSE(names.empty());
  for (const std::string& name : names) {
    ASSERT_TRUE(ForceSimdTarget(name)) << name;
    const SimdTarget t = ActiveSimdTarget();
    if (name == "avx512") EXPECT_EQ(t.float_lanes, 16) << t.name;
    if (name == "avx2") EXPECT_EQ(t.float_lanes, 8) << t.name;
    if (name == "sse4") EXPECT_EQ(t.float_lanes, 4) << t.name;
    if (name == "scalar") EXPECT_LE(t.float_lanes, 4) << t.name;
  }
  EXPECT_TRUE(ForceSimdTarget("auto"));
  EXPECT_FALSE(ForceSimdTarget("neon"));
  EXPECT_FALSE(CompiledSimdTargets().empty());
}

}  // namespace
}  // namespace lanes
