#pragma once
// One GoogleTest case per SIMD target: a value-parameterised fixture that forces dynamic
// dispatch to its target for the test's duration, and the instantiation over the targets this
// binary was compiled for and this CPU runs, with the target's name in the test name
// ("Suite/Test/avx2"), so a failure names its target and each target counts as its own case.
// Highway's hwy/tests/hwy_gtest.h (HWY_EXPORT_AND_TEST_P) does the same for its own tests.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "simd/simd_targets.h"

namespace lanes::testing {

/// The ForceSimdTarget names of the compiled targets this CPU runs, best first.
inline std::vector<std::string> SimdTargetParams() { return AvailableSimdTargetNames(); }

/// The test-name suffix for a target parameter: its ForceSimdTarget name.
inline std::string SimdTargetTestName(const ::testing::TestParamInfo<std::string>& info) {
  return info.param;
}

/// Fixture of a per-target test: dispatch is forced to GetParam() from SetUp to TearDown,
/// and "auto" is restored afterwards even when the test fails.
class SimdTargetTest : public ::testing::TestWithParam<std::string> {
 public:
  /// The target of the per-target test running now, or nullptr outside one; helpers that
  /// would otherwise visit every target (wide_testing::ForEachSimdTarget) visit only this.
  static const std::string* Current() { return current_(); }

 protected:
  void SetUp() override {
    ASSERT_TRUE(ForceSimdTarget(GetParam())) << GetParam();
    current_() = &GetParam();
  }
  void TearDown() override {
    current_() = nullptr;
    ForceSimdTarget("auto");
  }

 private:
  static const std::string*& current_() {
    static const std::string* target = nullptr;
    return target;
  }
};

}  // namespace lanes::testing

/// Instantiates the TEST_Ps of fixture `suite` (derived from SimdTargetTest) once per target.
#define LANES_INSTANTIATE_PER_SIMD_TARGET(suite)                                          \
  INSTANTIATE_TEST_SUITE_P(Simd, suite, ::testing::ValuesIn(::lanes::testing::SimdTargetParams()), \
                           ::lanes::testing::SimdTargetTestName)
