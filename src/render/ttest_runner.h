#pragma once
// Nori's <test type="ttest"> root: renders each child scene's mean image luminance by Monte
// Carlo and checks it against the given reference with Student's t-test.

#include <cstdint>
#include <string>

namespace lanes {

struct SceneNode;

/// Runs the test file whose parsed root is `root`. Prints one line per test and
/// "Passed k/n tests."; returns the number of failures. Throws Error for a malformed test
/// (wrong reference count, unsupported mode).
int RunStatisticalTest(const SceneNode& root, const std::string& path, uint64_t seed, bool quiet);

/// One scene-mode t-test, for tests of lanes itself: the p-value of the sample mean of
/// `sample_count` luminance samples of scene `scene_node` against `reference`, and the mean.
struct TTestOutcome {
  double mean = 0, variance = 0, p_value = 0;
};
TTestOutcome RunSceneTTest(const SceneNode& scene_node, const std::string& path, uint64_t sample_count,
                           double reference, uint64_t seed);

}  // namespace lanes
