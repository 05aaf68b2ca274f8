// Nori's statistical test roots for BSDFs: <test type="ttest"> in BSDF mode against
// references computed independently of the sampling code (closed forms and quadrature of
// Eval·cos), <test type="chi2test">, and the `lanes warptest` command.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "harness/chi2.h"
#include "core/error.h"
#include "render/materials/bsdf.h"
#include "harness/chi2_runner.h"
#include "harness/ttest_runner.h"
#include "scene/scene_node.h"
#include "scene/xml_reader.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::RunLanesBinary;
using testing::TempDir;
using testing::WriteFile;

constexpr double kPiD = 3.14159265358979323846;

int RunTestText(const std::string& xml) {
  auto root = ParseSceneText(xml, "ttest.xml");
  return RunStatisticalTest(*root, "ttest.xml", 1, /*quiet=*/true);
}

std::string List(const std::vector<double>& v) {
  std::string s;
  char buf[32];
  for (double x : v) {
    std::snprintf(buf, sizeof buf, "%s%.9g", s.empty() ? "" : ", ", x);
    s += buf;
  }
  return s;
}

TEST(BsdfTTest, DiffuseMeanWeightIsTheAlbedoLuminance) {
  const Vec3 a1(0.5f), a2(0.1f, 0.7f, 0.3f);
  const std::vector<double> refs = {Luminance(a1), Luminance(a1), Luminance(a1),
                                    Luminance(a2), Luminance(a2), Luminance(a2)};
  const std::string body = R"(<bsdf type="diffuse"/><bsdf type="diffuse"><color name="albedo" value="0.1 0.7 0.3"/></bsdf>)";
  EXPECT_EQ(RunTestText(R"(<test type="ttest"><string name="angles" value="0, 30, 80"/><string name="references" value=")" +
                        List(refs) + "\"/>" + body + "</test>"),
            0);
  // Negative control: the second bsdf's references in the first's place fail (the albedos
  // differ in luminance by far more than the noise) — and the order is bsdf-major.
  std::vector<double> swapped = {Luminance(a2), Luminance(a2), Luminance(a2), Luminance(a1), Luminance(a1), Luminance(a1)};
  EXPECT_EQ(RunTestText(R"(<test type="ttest"><string name="angles" value="0, 30, 80"/><string name="references" value=")" +
                        List(swapped) + "\"/>" + body + "</test>"),
            6);
  // Below the surface a diffuse BSDF reflects nothing: the mean is 0.
  EXPECT_EQ(RunTestText(R"(<test type="ttest"><string name="angles" value="120"/><string name="references" value="0"/>)" +
                        std::string(R"(<bsdf type="diffuse"/></test>)")),
            0);
}

/// ∫ f(wi, wo) cos θo dωo by quadrature of Eval: the expectation of Sample's weight.
double DirectionalAlbedo(const Bsdf& b, double theta_deg) {
  const double t = theta_deg * kPiD / 180;
  const Vec3 wi(float(std::sin(t)), 0.0f, float(std::cos(t)));
  auto f = [&](double ct, double phi) { return double(Luminance(b.Eval(wi, CosThetaPhiToDirection(ct, phi), Vec2()))) * ct; };
  // The lobe lies in the plane of incidence; splitting φ there helps the adaptive rule.
  double sum = 0;
  for (int q = 0; q < 4; ++q) sum += AdaptiveSimpson2D(f, 0, q * kPiD / 2, 1, (q + 1) * kPiD / 2, 1e-8, 16);
  return sum;
}

TEST(BsdfTTest, MicrofacetAndConductorMatchQuadrature) {
  const std::string microfacet =
      R"(<bsdf type="microfacet"><float name="alpha" value="0.3"/><color name="kd" value="0.2 0.3 0.1"/></bsdf>)";
  const std::string conductor = R"(<bsdf type="roughconductor"><float name="alpha" value="0.4"/></bsdf>)";
  const double angles[] = {0, 40, 70};
  std::vector<double> refs;
  for (const std::string& xml : {microfacet, conductor}) {
    auto root = ParseSceneText("<scene>" + xml + "</scene>", "b.xml");
    const Bsdf b = LoadBsdf(*root->children[0]);
    for (double a : angles) refs.push_back(DirectionalAlbedo(b, a));
  }
  const std::string head = R"(<test type="ttest"><string name="angles" value="0, 40, 70"/><string name="references" value=")";
  EXPECT_EQ(RunTestText(head + List(refs) + "\"/>" + microfacet + conductor + "</test>"), 0) << List(refs);
  // Negative control: 3% off is far outside the noise of 100000 samples.
  std::vector<double> off = refs;
  for (double& r : off) r *= 1.03;
  EXPECT_EQ(RunTestText(head + List(off) + "\"/>" + microfacet + conductor + "</test>"), 6);
}

/// The smooth dielectric's mean weight: F·1 + (1 − F)·(ηi/ηt)², with F from complex-free
/// textbook amplitudes in double precision.
double DielectricMean(double theta_deg, double n1, double n2) {
  const double ci = std::cos(theta_deg * kPiD / 180), si = std::sin(theta_deg * kPiD / 180);
  const double st = n1 / n2 * si;
  if (st >= 1) return 1;
  const double ct = std::sqrt(1 - st * st);
  const double rs = (n1 * ci - n2 * ct) / (n1 * ci + n2 * ct), rp = (n2 * ci - n1 * ct) / (n2 * ci + n1 * ct);
  const double f = 0.5 * (rs * rs + rp * rp);
  return f + (1 - f) * (n1 / n2) * (n1 / n2);
}

TEST(BsdfTTest, DielectricMeanWeightFollowsFresnel) {
  // Angles above 90 send wi inside the glass (the IORs swap); 130 (50 degrees inside) is
  // beyond the critical angle of 41.8 degrees.
  const std::vector<double> refs = {DielectricMean(0, 1, 1.5), DielectricMean(60, 1, 1.5), DielectricMean(30, 1.5, 1),
                                    DielectricMean(50, 1.5, 1)};
  EXPECT_EQ(RunTestText(R"(<test type="ttest"><string name="angles" value="0, 60, 150, 130"/><string name="references" value=")" +
                        List(refs) +
                        R"("/><bsdf type="dielectric"><float name="intIOR" value="1.5"/><float name="extIOR" value="1"/></bsdf></test>)"),
            0)
      << List(refs);
  EXPECT_NEAR(refs[3], 1.0, 1e-12);  // total internal reflection
}

TEST(BsdfTTest, MalformedBsdfModeFiles) {
  auto expect_error = [](const std::string& xml, const std::string& what) {
    try {
      RunTestText(xml);
      ADD_FAILURE() << "expected an error for " << xml;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error(R"(<test type="ttest"><string name="angles" value="0, 30"/><string name="references" value="0.5"/><bsdf type="diffuse"/></test>)",
               "'references' has 1 values for 1 bsdfs x 2 angles");
  expect_error(R"(<test type="ttest"><string name="references" value="0.5"/><bsdf type="diffuse"/></test>)", "needs 'angles'");
  expect_error(R"(<test type="ttest"><string name="angles" value="0, abc"/><string name="references" value="0.5, 0.5"/><bsdf type="diffuse"/></test>)",
               "'angles'");
  expect_error(R"(<test type="ttest"><string name="angles" value="200"/><string name="references" value="0.5"/><bsdf type="diffuse"/></test>)",
               "[0, 180]");
  expect_error(R"(<test type="ttest"><string name="angles" value="0"/><string name="references" value="0.5, 1"/><bsdf type="diffuse"/><scene/></test>)",
               "either scenes or bsdfs");
  expect_error(R"(<test type="ttest"><string name="angles" value="0"/><string name="references" value="0.5"/><bsdf type="velvet"/></test>)",
               "unknown bsdf type 'velvet'");
}

TEST(BsdfTTest, ResultDoesNotDependOnTheStreamLayout) {
  // Same seed and stream, same numbers: the parallel chunks merge deterministically.
  Bsdf b;
  b.type = BsdfType::kMicrofacet;
  b.alpha = 0.2f;
  const TTestOutcome x = RunBsdfTTest(b, 30, 50000, 0.5, 7, 3), y = RunBsdfTTest(b, 30, 50000, 0.5, 7, 3);
  EXPECT_EQ(x.mean, y.mean);
  EXPECT_EQ(x.variance, y.variance);
  const TTestOutcome z = RunBsdfTTest(b, 30, 50000, 0.5, 8, 3);
  EXPECT_NE(x.mean, z.mean);
}

constexpr const char* kChi2File = R"(<test type="chi2test">
  <integer name="sampleCount" value="200000"/>
  <integer name="testCount" value="3"/>
  <bsdf type="diffuse"/>
  <bsdf type="microfacet">
    <float name="alpha" value="0.3"/><float name="intIOR" value="1.5"/><float name="extIOR" value="1.01"/>
    <color name="kd" value="0.2, 0.1, 0.6"/>
  </bsdf>
  <bsdf type="roughconductor"><float name="alpha" value="0.2"/></bsdf>
  <bsdf type="dielectric"/>
</test>)";

TEST(Chi2TestRoot, CorrectBsdfsPass) {
  auto root = ParseSceneText(kChi2File, "chi2.xml");
  EXPECT_EQ(RunChi2Test(*root, "chi2.xml", 3, /*quiet=*/true), 0);
  // The same file through the generic entry point the command line uses.
  EXPECT_EQ(RunStatisticalTest(*root, "chi2.xml", 4, /*quiet=*/true), 0);
}

TEST(Chi2TestRoot, MalformedFiles) {
  for (auto [xml, what] : {std::pair{R"(<test type="chi2test"><scene/></test>)", "expected <bsdf>"},
                           std::pair{R"(<test type="chi2test"/>)", "has no <bsdf>"},
                           std::pair{R"(<test type="chi2test"><integer name="resolution" value="0"/><bsdf type="diffuse"/></test>)",
                                     "'resolution' must be between"},
                           std::pair{R"(<test type="chi2test"><integer name="sampleCount" value="0"/><bsdf type="diffuse"/></test>)",
                                     "'sampleCount' must be -1"}}) {
    auto root = ParseSceneText(xml, "chi2.xml");
    try {
      RunChi2Test(*root, "chi2.xml", 0, true);
      ADD_FAILURE() << "expected an error for " << xml;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
}

TEST(WarptestCommand, ExitStatusFollowsTheVerdict) {
  auto ok = RunLanesBinary("warptest cosine_hemisphere --samples 200000 --seed 3");
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("PASS"), std::string::npos) << ok.output;
  auto json = RunLanesBinary("warptest microfacet_brdf --alpha 0.2 --kd 0.4 --theta 60 --samples 200000 --json");
  EXPECT_EQ(json.status, 0) << json.output;
  EXPECT_NE(json.output.find("\"result\": \"pass\""), std::string::npos) << json.output;
  auto bad = RunLanesBinary("warptest cosine_hemisphere --pdf uniform_hemisphere --samples 200000");
  EXPECT_EQ(bad.status, 1) << bad.output;
  EXPECT_NE(bad.output.find("FAIL"), std::string::npos) << bad.output;
  for (const char* usage : {"warptest", "warptest nosuch", "warptest beckmann --alpha 0", "warptest disk --pdf beckmann",
                            "warptest tent --samples x"}) {
    auto r = RunLanesBinary(usage);
    EXPECT_EQ(r.status, 2) << usage << ": " << r.output;
  }
}

TEST(WarptestCommand, Chi2TestFileRunsFromTheCommandLine) {
  TempDir dir;
  WriteFile(dir.File("chi2.xml"), kChi2File);
  auto r = RunLanesBinary("'" + dir.File("chi2.xml") + "'");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("Passed 12/12 tests."), std::string::npos) << r.output;
}

}  // namespace
}  // namespace lanes
