#include "harness/ttest_runner.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "harness/statistics.h"
#include "render/materials/bsdf.h"
#include "harness/chi2_runner.h"
#include "render/integrators/integrator.h"
#include "render/assembly/scene_loader.h"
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
    std::vector<SampleStream> samples;
    samples.reserve(n);
    for (uint64_t k = begin; k < end; ++k) {
      // Stream by sample index alone: the result does not depend on how samples are chunked.
      Pcg32 rng = SampleRng(seed, 0xC0FFEEull, k);
      const Vec2 pos(rng.NextFloat() * float(scene.camera.width()), rng.NextFloat() * float(scene.camera.height()));
      rays.Set(size_t(k - begin), scene.camera.GenerateRay(pos));
      samples.emplace_back(rng);
    }
    std::vector<Vec3> radiance(n);
    const std::unique_ptr<IntegratorScratch> scratch = scene.integrator->NewScratch();
    scene.integrator->Li(scene, rays, TraceOptions{}, samples, *scratch, radiance);
    for (const Vec3& l : radiance) per_chunk[c].Add(Luminance(l));
  });
  RunningStats total;
  for (const RunningStats& s : per_chunk) total.Merge(s);
  return total;
}

/// A comma/space list of finite numbers, with the scene's number rules.
std::vector<double> ParseNumberList(const PropertyList& p, const char* name) {
  const std::string text = p.GetString(name);
  std::vector<double> values;
  for (const ValueToken& token : SplitValueList(text)) {
    float v = 0;
    ValueError error;
    if (!ParseFloatToken(token.text, &v, &error))
      throw Error(p.LocationOf(name), std::string("'") + name + "': " + error.message);
    values.push_back(v);
  }
  return values;
}

/// Nori's statistic: the variance is floored so that a noiseless estimator is still tested.
double TTestPValue(double mean, double variance, double reference, uint64_t n) {
  const double t = std::fabs(mean - reference) * std::sqrt(double(n) / std::max(variance, 1e-5));
  return StudentTTwoSidedPValue(t, double(n - 1));
}


void WarnUnreadProperties(const SceneNode& node) {
  for (const std::string& name : node.properties.UnreadNames())
    Warn(node.properties.LocationOf(name).ToString() + ": property '" + name + "' is not used by <" + node.tag +
         " type=\"" + node.type + "\">");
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
  out.p_value = TTestPValue(out.mean, out.variance, reference, sample_count);
  return out;
}

TTestOutcome RunBsdfTTest(const Bsdf& bsdf, double theta_deg, uint64_t sample_count, double reference, uint64_t seed,
                          uint64_t stream) {
  const double theta = theta_deg * 3.14159265358979323846 / 180.0;
  const Vec3 wi(float(std::sin(theta)), 0.0f, float(std::cos(theta)));
  const uint64_t chunks = (sample_count + kChunk - 1) / kChunk;
  std::vector<RunningStats> per_chunk(chunks);
  tbb::parallel_for(uint64_t(0), chunks, [&](uint64_t c) {
    const uint64_t end = std::min(sample_count, (c + 1) * kChunk);
    for (uint64_t k = c * kChunk; k < end; ++k) {
      Pcg32 rng = SampleRng(seed, stream, k);
      const float u0 = rng.NextFloat();
      const Vec2 u(u0, rng.NextFloat());
      BsdfSample s;
      // A failed sample carries no light: its value is 0, as in Nori (sample() returns 0).
      per_chunk[c].Add(bsdf.Sample(wi, u, Vec2(), &s) ? double(Luminance(s.weight)) : 0.0);
    }
  });
  RunningStats stats;
  for (const RunningStats& part : per_chunk) stats.Merge(part);
  TTestOutcome out;
  out.mean = stats.mean;
  out.variance = stats.Variance();
  out.p_value = TTestPValue(out.mean, out.variance, reference, sample_count);
  return out;
}

int RunStatisticalTest(const SceneNode& root, const std::string& path, uint64_t seed, bool quiet) {
  if (root.type == "chi2test") return RunChi2Test(root, path, seed, quiet);
  if (root.type != "ttest") throw Error(root.location, "unknown test type '" + root.type + "' (expected ttest or chi2test)");
  const PropertyList& p = root.properties;
  const double alpha = p.GetFloat("significanceLevel", 0.01f);
  if (!(alpha > 0 && alpha < 1)) throw Error(root.location, "'significanceLevel' must be in (0, 1)");
  const int sample_count = p.GetInteger("sampleCount", 100000);
  if (sample_count < 2) throw Error(root.location, "'sampleCount' must be at least 2");
  const std::vector<double> refs = ParseNumberList(p, "references");

  std::vector<const SceneNode*> scenes, bsdf_nodes;
  for (const auto& child : root.children) {
    if (child->tag == "scene") {
      scenes.push_back(child.get());
    } else if (child->tag == "bsdf") {
      bsdf_nodes.push_back(child.get());
    } else {
      throw Error(child->location, "<" + child->tag + "> is not allowed inside <test>; expected <scene> or <bsdf>");
    }
  }
  if (!scenes.empty() && !bsdf_nodes.empty())
    throw Error(bsdf_nodes[0]->location, "a t-test tests either scenes or bsdfs, not both (the first <scene> is at " +
                                             scenes[0]->location.ToString() + ")");
  if (scenes.empty() && bsdf_nodes.empty()) throw Error(root.location, "the t-test has no <scene> or <bsdf> to test");

  // One entry per t-test, in reference order.
  struct Case {
    const SceneNode* node;
    double angle;
  };
  std::vector<Case> cases;
  std::vector<Bsdf> bsdfs;
  if (!bsdf_nodes.empty()) {
    if (!p.Has("angles")) throw Error(root.location, "a BSDF-mode t-test needs 'angles' (incident angles in degrees)");
    const std::vector<double> angles = ParseNumberList(p, "angles");
    if (angles.empty()) throw Error(p.LocationOf("angles"), "'angles' lists no angle");
    for (double a : angles)
      if (!(a >= 0 && a <= 180))
        throw Error(p.LocationOf("angles"), "'angles' must be in [0, 180] degrees from the normal");
    for (const SceneNode* node : bsdf_nodes) {
      bsdfs.push_back(LoadBsdf(*node));
      WarnUnreadProperties(*node);
      for (double a : angles) cases.push_back({node, a});
    }
    if (refs.size() != cases.size())
      throw Error(p.LocationOf("references"), "'references' has " + std::to_string(refs.size()) + " values for " +
                                                  std::to_string(bsdf_nodes.size()) + " bsdfs x " +
                                                  std::to_string(angles.size()) + " angles (one per bsdf and angle, "
                                                  "bsdf-major)");
  } else {
    if (p.Has("angles")) p.GetString("angles");  // BSDF mode's; meaningless for scenes
    for (const SceneNode* node : scenes) cases.push_back({node, 0.0});
    if (refs.size() != cases.size())
      throw Error(p.LocationOf("references"), "'references' has " + std::to_string(refs.size()) + " values for " +
                                                  std::to_string(scenes.size()) + " scenes");
  }
  WarnUnreadProperties(root);

  // Šidák correction: the family of tests together keeps the significance level.
  const double level = SidakLevel(alpha, int(cases.size()));
  const size_t angles_per_bsdf = bsdf_nodes.empty() ? 1 : cases.size() / bsdf_nodes.size();
  int passed = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    TTestOutcome o;
    std::string what = cases[i].node->location.ToString();
    if (bsdf_nodes.empty()) {
      o = RunSceneTTest(*cases[i].node, path, uint64_t(sample_count), refs[i], seed);
    } else {
      const Bsdf& bsdf = bsdfs[i / angles_per_bsdf];
      o = RunBsdfTTest(bsdf, cases[i].angle, uint64_t(sample_count), refs[i], seed, uint64_t(i));
      char buf[64];
      std::snprintf(buf, sizeof buf, ", %s, angle %g", BsdfTypeName(bsdf.type), cases[i].angle);
      what += buf;
    }
    const bool ok = o.p_value > level;
    passed += ok;
    if (!quiet)
      std::printf("Test %zu/%zu (%s): mean %.6g, reference %.6g, variance %.4g, p-value %.4g (level %.4g): %s\n", i + 1,
                  cases.size(), what.c_str(), o.mean, refs[i], o.variance, o.p_value, level, ok ? "passed" : "FAILED");
  }
  std::printf("Passed %d/%zu tests.\n", passed, cases.size());
  return int(cases.size()) - passed;
}

}  // namespace lanes
