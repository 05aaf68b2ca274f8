#pragma once
// Nori's <test type="chi2test"> root: for each child <bsdf> and a few random incident
// directions, a χ² test of the BSDF's sampling against its pdf (harness/sampling_chi2.h).

#include <cstdint>
#include <string>

namespace lanes {

struct SceneNode;

/// Runs the chi2test file whose parsed root is `root` (properties significanceLevel 0.01,
/// resolution 10, minExpFrequency 5, sampleCount −1 = cells × 5000, testCount 5; children
/// are <bsdf>s). Prints one line per test (unless quiet) and "Passed k/n tests."; returns the
/// number of failures. The family of testCount × bsdfs tests is Šidák-corrected. Delta BSDFs
/// (mirror, dielectric), which Nori's test cannot handle, get the discrete test of
/// Chi2TestBsdf. Throws Error for a malformed test file.
int RunChi2Test(const SceneNode& root, const std::string& path, uint64_t seed, bool quiet);

}  // namespace lanes
