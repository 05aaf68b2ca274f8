#include "render/ttest_runner.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/error.h"
#include "core/statistics.h"
#include "render/integrator.h"
#include "render/scene_loader.h"
#include "scene/scene_node.h"
#include "scene/value_parsing.h"

namespace lanes {
namespace {

constexpr uint64_t kChunk = 4096;  // samples per batch

/// Mean and variance of the luminance of Li over uniform image positions (Nori's scene mode).
RunningStats SampleScene(const Scene& scene, uint64_t sample_count, uint64_t seed) {
  const uint64_t chunks = (sample_count + kChunk - 1) / kChunk;
  std::vector<RunningStats> per_chunk(chunks);
  tbb::parallel_for(uint64_t(0), chunks, [&](uint64_t c) {
    const uint64_t begin = c * kChunk, end = std::min(sample_count, begin + kChunk);
    const size_t n = size_t(end - begin);
    RayBatch rays;
    rays.Resize(n);
    std::vector<Pcg32> rngs;
    rngs.reserve(n);
    for (uint64_t k = begin; k < end; ++k) {
      // Stream by sample index alone: the result does not depend on how samples are chunked.
      Pcg32 rng = SampleRng(seed, 0xC0FFEEull, k);
      const Vec2 pos(rng.NextFloat() * float(scene.camera.width()), rng.NextFloat() * float(scene.camera.height()));
      rays.Set(size_t(k - begin), scene.camera.GenerateRay(pos));
      rngs.push_back(rng);
    }
    std::vector<Vec3> radiance(n);
    TraceScratch scratch;
    scene.integrator->Li(scene, rays, rngs, scratch, radiance);
    for (const Vec3& l : radiance) per_chunk[c].Add(Luminance(l));
  });
  RunningStats total;
  for (const RunningStats& s : per_chunk) total.Merge(s);
  return total;
}

std::vector<double> ParseReferences(const SceneNode& root) {
  const std::string text = root.properties.GetString("references");
  std::vector<double> refs;
  for (const ValueToken& token : SplitValueList(text)) {
    // The same number rules as every other scene value (finite floats only).
    float v = 0;
    ValueError error;
    if (!ParseFloatToken(token.text, &v, &error))
      throw Error(root.properties.LocationOf("references"), "'references': " + error.message);
    refs.push_back(v);
  }
  return refs;
}

}  // namespace

TTestOutcome RunSceneTTest(const SceneNode& scene_node, const std::string& path, uint64_t sample_count,
                           double reference, uint64_t seed) {
  Scene scene = AssembleScene(scene_node, path);
  scene.BuildAccel();
  const RunningStats stats = SampleScene(scene, sample_count, seed);
  TTestOutcome out;
  out.mean = stats.mean;
  out.variance = stats.Variance();
  // Nori's statistic: the variance is floored so that a noiseless estimator is still tested.
  const double t = std::fabs(stats.mean - reference) * std::sqrt(double(sample_count) / std::max(out.variance, 1e-5));
  out.p_value = StudentTTwoSidedPValue(t, double(sample_count - 1));
  return out;
}

int RunStatisticalTest(const SceneNode& root, const std::string& path, uint64_t seed, bool quiet) {
  if (root.type == "chi2test")
    throw Error(root.location, "chi2test needs BSDF sampling, which this version of lanes does not have yet");
  if (root.type != "ttest") throw Error(root.location, "unknown test type '" + root.type + "' (expected ttest or chi2test)");
  const PropertyList& p = root.properties;
  const double alpha = p.GetFloat("significanceLevel", 0.01f);
  if (!(alpha > 0 && alpha < 1)) throw Error(root.location, "'significanceLevel' must be in (0, 1)");
  const int sample_count = p.GetInteger("sampleCount", 100000);
  if (sample_count < 2) throw Error(root.location, "'sampleCount' must be at least 2");
  const std::vector<double> refs = ParseReferences(root);
  if (p.Has("angles")) p.GetString("angles");  // BSDF mode's; checked below

  std::vector<const SceneNode*> scenes;
  for (const auto& child : root.children) {
    if (child->tag == "bsdf")
      throw Error(child->location, "BSDF-mode t-tests need BSDF sampling, which this version of lanes does not have yet");
    if (child->tag != "scene") throw Error(child->location, "<" + child->tag + "> is not allowed inside <test>; expected <scene>");
    scenes.push_back(child.get());
  }
  if (scenes.empty()) throw Error(root.location, "the t-test has no <scene> to test");
  if (refs.size() != scenes.size())
    throw Error(p.LocationOf("references"), "'references' has " + std::to_string(refs.size()) + " values for " +
                                                std::to_string(scenes.size()) + " scenes");

  // Šidák correction: the family of tests together keeps the significance level.
  const double level = 1.0 - std::pow(1.0 - alpha, 1.0 / double(scenes.size()));
  int passed = 0;
  for (size_t i = 0; i < scenes.size(); ++i) {
    const TTestOutcome o = RunSceneTTest(*scenes[i], path, uint64_t(sample_count), refs[i], seed);
    const bool ok = o.p_value > level;
    passed += ok;
    if (!quiet)
      std::printf("Test %zu/%zu (%s): mean %.6g, reference %.6g, variance %.4g, p-value %.4g (level %.4g): %s\n", i + 1,
                  scenes.size(), scenes[i]->location.ToString().c_str(), o.mean, refs[i], o.variance, o.p_value,
                  level, ok ? "passed" : "FAILED");
  }
  std::printf("Passed %d/%zu tests.\n", passed, scenes.size());
  return int(scenes.size()) - passed;
}

}  // namespace lanes
