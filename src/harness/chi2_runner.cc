#include "harness/chi2_runner.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "core/rng.h"
#include "harness/statistics.h"
#include "render/materials/bsdf.h"
#include "harness/sampling_chi2.h"
#include "scene/scene_node.h"

namespace lanes {
namespace {

// Keeps one table's sampling and integration well under a minute; Nori's default is 1e6.
constexpr int kMaxSampleCount = 1 << 30;
constexpr int kMaxResolution = 1000;

void WarnUnreadProperties(const SceneNode& node) {
  for (const std::string& name : node.properties.UnreadNames())
    Warn(node.properties.LocationOf(name).ToString() + ": property '" + name + "' is not used by <" + node.tag +
         " type=\"" + node.type + "\">");
}

int IntegerInRange(const PropertyList& p, const char* name, int def, int lo, int hi) {
  const int v = p.GetInteger(name, def);
  if (v < lo || v > hi)
    throw Error(p.Has(name) ? p.LocationOf(name) : p.object_location(),
                std::string("'") + name + "' must be between " + std::to_string(lo) + " and " + std::to_string(hi) +
                    ", got " + std::to_string(v));
  return v;
}


}  // namespace

int RunChi2Test(const SceneNode& root, const std::string& path, uint64_t seed, bool quiet) {
  const PropertyList& p = root.properties;
  const double alpha = p.GetFloat("significanceLevel", 0.01f);
  if (!(alpha > 0 && alpha < 1))
    throw Error(p.Has("significanceLevel") ? p.LocationOf("significanceLevel") : root.location,
                "'significanceLevel' must be in (0, 1)");
  const int resolution = IntegerInRange(p, "resolution", 10, 1, kMaxResolution);
  const int min_expected = IntegerInRange(p, "minExpFrequency", 5, 0, 1 << 20);
  const int sample_count = p.GetInteger("sampleCount", -1);
  if (sample_count != -1 && (sample_count < 1 || sample_count > kMaxSampleCount))
    throw Error(p.LocationOf("sampleCount"), "'sampleCount' must be -1 (automatic) or between 1 and " +
                                                 std::to_string(kMaxSampleCount) + ", got " + std::to_string(sample_count));
  const int test_count = IntegerInRange(p, "testCount", 5, 1, 10000);

  std::vector<std::pair<const SceneNode*, Bsdf>> bsdfs;
  for (const auto& child : root.children) {
    if (child->tag != "bsdf")
      throw Error(child->location, "<" + child->tag + "> is not allowed inside <test type=\"chi2test\">; expected <bsdf>");
    bsdfs.emplace_back(child.get(), LoadBsdf(*child));
    WarnUnreadProperties(*child);
  }
  WarnUnreadProperties(root);
  if (bsdfs.empty()) throw Error(root.location, "the chi2test has no <bsdf> to test");

  const int total = test_count * int(bsdfs.size());
  SamplingChi2Options options;
  options.resolution = resolution;
  options.min_expected = min_expected;
  options.sample_count = sample_count > 0 ? uint64_t(sample_count) : 0;
  options.level = SidakLevel(alpha, total);
  options.seed = seed;
  int passed = 0, index = 0;
  for (const auto& [node, bsdf] : bsdfs) {
    for (int t = 0; t < test_count; ++t, ++index) {
      // Nori's incident directions: cos θ uniform in [0, 1), φ uniform.
      Pcg32 rng = SampleRng(seed, 0xC4121E57ull, uint64_t(index));
      const float cos_theta = rng.NextFloat();
      const float phi = 2.0f * kPi * rng.NextFloat();
      const float sin_theta = std::sqrt(std::max(0.0f, 1.0f - cos_theta * cos_theta));
      const Vec3 wi(sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta);
      options.stream = uint64_t(index);
      const Chi2Result r = Chi2TestBsdf(bsdf, wi, options);
      passed += r.passed;
      if (!quiet)
        std::printf("Test %d/%d (%s at %s, wi = %.4f %.4f %.4f%s): %s\n", index + 1, total, BsdfTypeName(bsdf.type),
                    node->location.ToString().c_str(), wi.x, wi.y, wi.z,
                    bsdf.IsDelta() ? ", discrete reflect/refract test" : "", r.Summary().c_str());
    }
  }
  std::printf("Passed %d/%d tests.\n", passed, total);
  (void)path;
  return total - passed;
}

}  // namespace lanes
