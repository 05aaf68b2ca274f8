#pragma once
// Nori's <test type="ttest"> root: estimates each child scene's mean image luminance (scene
// mode) or each child BSDF's mean sampling weight per incident angle (BSDF mode) by Monte
// Carlo and checks it against the given reference with Student's t-test. The same entry point
// runs <test type="chi2test"> (harness/chi2_runner.h).

#include <cstdint>
#include <string>

namespace lanes {

struct SceneNode;
struct Bsdf;

/// Runs the test file whose parsed root is `root` (ttest or chi2test). Prints one line per
/// test and "Passed k/n tests."; returns the number of failures. Throws Error for a malformed
/// test (wrong reference count, scenes and bsdfs mixed, bad angles).
///
/// BSDF mode: `angles` lists incident angles θ in degrees; wi = (sin θ, 0, cos θ). References
/// are ordered bsdf-major: all angles of the first <bsdf>, then the second's, so there are
/// bsdfs × angles of them (with one <bsdf> this is Nori's one reference per angle).
int RunStatisticalTest(const SceneNode& root, const std::string& path, uint64_t seed, bool quiet);

/// One scene-mode t-test, for tests of lanes itself: the p-value of the sample mean of
/// `sample_count` luminance samples of scene `scene_node` against `reference`, and the mean.
struct TTestOutcome {
  double mean = 0, variance = 0, p_value = 0;
};
TTestOutcome RunSceneTTest(const SceneNode& scene_node, const std::string& path, uint64_t sample_count,
                           double reference, uint64_t seed);


/// One BSDF-mode t-test: `sample_count` values of the luminance of Sample's weight (0 where
/// Sample fails) for wi at theta_deg from the normal, against `reference` (whose expectation is
/// the directional albedo ∫ f |cos θo| dωo). Deterministic for a seed and stream, whatever the
/// thread count.
TTestOutcome RunBsdfTTest(const Bsdf& bsdf, double theta_deg, uint64_t sample_count, double reference, uint64_t seed,
                          uint64_t stream);

}  // namespace lanes
