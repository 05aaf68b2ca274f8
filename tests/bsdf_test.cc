// The BSDFs of render/materials/bsdf.h: sampling against the pdf (χ², fixed seeds), the pdf's mass, the
// sampling weight against Eval·cos/Pdf, reciprocity, and the Fresnel behaviour of the smooth
// and conductor interfaces against independent formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "harness/chi2.h"
#include "core/rng.h"
#include "harness/statistics.h"
#include "core/warp.h"
#include "render/materials/bsdf.h"
#include "render/materials/fresnel.h"
#include "harness/sampling_chi2.h"

namespace lanes {
namespace {

constexpr double kPiD = 3.14159265358979323846;

Bsdf Diffuse(Vec3 albedo) {
  Bsdf b;
  b.type = BsdfType::kDiffuse;
  b.albedo = albedo;
  return b;
}
Bsdf Microfacet(float alpha, Vec3 kd, float int_ior = 1.5046f, float ext_ior = 1.000277f) {
  Bsdf b;
  b.type = BsdfType::kMicrofacet;
  b.alpha = alpha;
  b.kd = kd;
  b.int_ior = int_ior;
  b.ext_ior = ext_ior;
  return b;
}
Bsdf Conductor(float alpha, Vec3 eta = Vec3(0.2f, 0.92f, 1.1f), Vec3 k = Vec3(3.9f, 2.45f, 2.14f)) {
  Bsdf b;
  b.type = BsdfType::kRoughConductor;
  b.alpha = alpha;
  b.eta = eta;
  b.k = k;
  return b;
}
Bsdf Dielectric(float int_ior = 1.5f, float ext_ior = 1.0f) {
  Bsdf b;
  b.type = BsdfType::kDielectric;
  b.int_ior = int_ior;
  b.ext_ior = ext_ior;
  return b;
}
Bsdf Mirror() {
  Bsdf b;
  b.type = BsdfType::kMirror;
  return b;
}

Vec3 FromAngle(double theta_deg, double phi_deg = 0) {
  const double t = theta_deg * kPiD / 180, p = phi_deg * kPiD / 180;
  return Vec3(float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)), float(std::cos(t)));
}

std::string Describe(const Bsdf& b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "type %d alpha %g kd %g,%g,%g", int(b.type), b.alpha, b.kd.x, b.kd.y, b.kd.z);
  return buf;
}

/// The non-delta BSDFs under test, at several roughnesses and diffuse weights.
std::vector<Bsdf> NonDeltaBsdfs() {
  return {Diffuse(Vec3(0.5f)),
          Microfacet(0.1f, Vec3(0.0f), 1.33f, 1.01f),  // Nori's chi2test-microfacet configurations
          Microfacet(0.3f, Vec3(0.2f, 0.1f, 0.6f), 1.5f, 1.01f),
          Microfacet(0.6f, Vec3(0.4f, 0.2f, 0.3f), 1.8f, 1.3f),
          Conductor(0.05f),
          Conductor(0.3f),
          Conductor(1.0f)};
}

TEST(BsdfChi2, SamplingMatchesPdf) {
  const std::vector<Bsdf> bsdfs = NonDeltaBsdfs();
  const double angles[] = {5, 45, 80};
  SamplingChi2Options options;
  options.sample_count = 300000;
  options.seed = 11;
  options.level = SidakLevel(0.01, int(bsdfs.size() * std::size(angles)));
  int index = 0;
  for (const Bsdf& b : bsdfs)
    for (double theta : angles) {
      options.stream = uint64_t(index++);
      const Chi2Result r = Chi2TestBsdf(b, FromAngle(theta, 30), options);
      EXPECT_TRUE(r.passed) << Describe(b) << " at " << theta << " deg: " << r.Summary();
    }
}

TEST(BsdfChi2, WrongPdfIsDetected) {
  // Diffuse sampling is cosine-weighted; a pdf claiming uniform hemisphere must fail.
  SamplingChi2Options options;
  options.sample_count = 300000;
  const Bsdf d = Diffuse(Vec3(0.5f));
  const int res = options.resolution;
  Chi2Table table(res, 2 * res, -1, 1, 0, 2 * kPiD);
  for (uint64_t k = 0; k < options.sample_count; ++k) {
    Pcg32 rng = SampleRng(5, 0, k);
    const float u0 = rng.NextFloat();
    BsdfSample s;
    if (!d.Sample(Vec3(0, 0, 1), Vec2(u0, rng.NextFloat()), Vec2(), &s)) continue;
    const Vec2 c = DirectionToCosThetaPhi(s.wo);
    table.Add(c.x, c.y);
  }
  table.IntegrateExpected([](double ct, double) { return ct > 0 ? 0.5 / kPiD : 0.0; }, double(options.sample_count));
  EXPECT_FALSE(table.Test(double(options.sample_count), 5, 0.01).passed);
}

/// ∫ pdf over the sphere, upper and lower hemispheres integrated separately (the pdf jumps at
/// the horizon).
double PdfIntegral(const Bsdf& b, Vec3 wi) {
  auto f = [&](double ct, double phi) { return double(b.Pdf(wi, CosThetaPhiToDirection(ct, phi))); };
  return AdaptiveSimpson2D(f, 0, 0, 1, 2 * kPiD, 1e-7, 14) + AdaptiveSimpson2D(f, -1, 0, 0, 2 * kPiD, 1e-7, 10);
}

/// The fraction of Sample calls that succeed for wi.
double AcceptanceRate(const Bsdf& b, Vec3 wi, uint64_t n, uint64_t seed) {
  uint64_t ok = 0;
  for (uint64_t k = 0; k < n; ++k) {
    Pcg32 rng = SampleRng(seed, 1, k);
    const float u0 = rng.NextFloat();
    BsdfSample s;
    ok += b.Sample(wi, Vec2(u0, rng.NextFloat()), Vec2(), &s);
  }
  return double(ok) / double(n);
}

TEST(BsdfPdf, IntegratesToTheAcceptedFraction) {
  // Diffuse loses nothing: exactly 1. The microfacet models lose the reflections that go below
  // the horizon, so their pdf mass is below 1 and must equal the fraction of samples kept.
  for (double theta : {0.0, 40.0, 75.0}) {
    const Vec3 wi = FromAngle(theta, 10);
    EXPECT_NEAR(PdfIntegral(Diffuse(Vec3(0.5f)), wi), 1.0, 1e-4);
    for (const Bsdf& b : {Microfacet(0.2f, Vec3(0.3f)), Microfacet(0.5f, Vec3(0.0f)), Conductor(0.2f), Conductor(0.7f)}) {
      const double mass = PdfIntegral(b, wi);
      EXPECT_LE(mass, 1.0 + 1e-3) << Describe(b) << " " << theta;
      const uint64_t n = 200000;
      const double rate = AcceptanceRate(b, wi, n, 3);
      // Binomial standard error of the rate; 5 sd plus the quadrature's own error.
      const double sd = std::sqrt(std::max(rate * (1 - rate), 1e-6) / double(n));
      EXPECT_NEAR(mass, rate, 5 * sd + 2e-3) << Describe(b) << " " << theta;
    }
  }
  // Below the surface nothing is sampled and the pdf is 0.
  EXPECT_EQ(PdfIntegral(Microfacet(0.3f, Vec3(0.3f)), FromAngle(120)), 0.0);
  EXPECT_EQ(PdfIntegral(Conductor(0.3f), FromAngle(120)), 0.0);
}

TEST(BsdfSample, WeightIsEvalCosOverPdf) {
  for (const Bsdf& b : NonDeltaBsdfs())
    for (double theta : {0.0, 30.0, 70.0, 89.0}) {
      const Vec3 wi = FromAngle(theta, 20);
      for (uint64_t k = 0; k < 2000; ++k) {
        Pcg32 rng = SampleRng(9, uint64_t(theta), k);
        const float u0 = rng.NextFloat();
        BsdfSample s;
        if (!b.Sample(wi, Vec2(u0, rng.NextFloat()), Vec2(), &s)) {
          EXPECT_EQ(s.weight, Vec3(0.0f));
          continue;
        }
        EXPECT_FALSE(s.delta);
        EXPECT_EQ(s.eta, 1.0f);
        EXPECT_NEAR(Length(s.wo), 1.0f, 1e-4f);
        EXPECT_GT(s.wo.z, 0.0f);
        EXPECT_NEAR(s.pdf, b.Pdf(wi, s.wo), 1e-3f * s.pdf);
        const Vec3 expected = b.Eval(wi, s.wo, Vec2()) * (s.wo.z / s.pdf);
        for (int c = 0; c < 3; ++c)
          ASSERT_NEAR(s.weight[c], expected[c], 2e-3f * std::max(1.0f, expected[c])) << Describe(b) << " " << theta;
      }
    }
}

TEST(BsdfEval, ReciprocalAndZeroBelowTheSurface) {
  for (const Bsdf& b : NonDeltaBsdfs())
    for (uint64_t k = 0; k < 500; ++k) {
      Pcg32 rng = SampleRng(10, 0, k);
      const float a = rng.NextFloat(), c = rng.NextFloat(), d = rng.NextFloat(), e = rng.NextFloat();
      const Vec3 wi = SquareToUniformSphere(Vec2(a, c)), wo = SquareToUniformSphere(Vec2(d, e));
      const Vec3 f1 = b.Eval(wi, wo, Vec2()), f2 = b.Eval(wo, wi, Vec2());
      for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(f1[ch], f2[ch], 1e-4f * std::max(1.0f, f1[ch])) << Describe(b);
      if (wi.z <= 0 || wo.z <= 0) {
        EXPECT_EQ(f1, Vec3(0.0f));
        EXPECT_EQ(b.Pdf(wi, wo), 0.0f);
      }
    }
}

TEST(BsdfEval, DiffuseAndDeltaValues) {
  const Bsdf d = Diffuse(Vec3(0.2f, 0.4f, 0.6f));
  const Vec3 f = d.Eval(FromAngle(30), FromAngle(60, 90), Vec2());
  EXPECT_NEAR(f.y, 0.4f / kPiD, 1e-7);
  EXPECT_NEAR(d.Pdf(FromAngle(30), FromAngle(60, 90)), std::cos(kPiD / 3) / kPiD, 1e-6);
  BsdfSample s;
  ASSERT_TRUE(d.Sample(FromAngle(30), Vec2(0.3f, 0.7f), Vec2(), &s));
  EXPECT_EQ(s.weight, Vec3(0.2f, 0.4f, 0.6f));
  EXPECT_FALSE(d.Sample(FromAngle(100), Vec2(0.3f, 0.7f), Vec2(), &s));
  EXPECT_EQ(s.weight, Vec3(0.0f));

  // Delta BSDFs: no density anywhere, the mirror reflects exactly with weight 1.
  const Bsdf m = Mirror();
  EXPECT_TRUE(m.IsDelta());
  EXPECT_EQ(m.Eval(FromAngle(30), FromAngle(30, 180), Vec2()), Vec3(0.0f));
  EXPECT_EQ(m.Pdf(FromAngle(30), FromAngle(30, 180)), 0.0f);
  const Vec3 wi = FromAngle(35, 20);
  ASSERT_TRUE(m.Sample(wi, Vec2(0.5f, 0.5f), Vec2(), &s));
  EXPECT_TRUE(s.delta);
  EXPECT_EQ(s.weight, Vec3(1.0f));
  EXPECT_NEAR(Length(s.wo - FromAngle(35, 200)), 0.0f, 1e-6f);
  EXPECT_FALSE(m.Sample(FromAngle(95), Vec2(0.5f, 0.5f), Vec2(), &s));
  EXPECT_EQ(m.Albedo(Vec2()), Vec3(1.0f));
  EXPECT_EQ(Microfacet(0.2f, Vec3(0.1f, 0.2f, 0.3f)).Albedo(Vec2()), Vec3(0.1f, 0.2f, 0.3f));
}

// --- Fresnel ------------------------------------------------------------------------------

/// The exact Fresnel reflectance for a complex relative index n (an independent reference:
/// complex arithmetic on the textbook amplitude coefficients).
double ComplexFresnel(double cos_i, std::complex<double> n) {
  const double sin2 = 1 - cos_i * cos_i;
  const std::complex<double> cos_t = std::sqrt(1.0 - sin2 / (n * n));
  const std::complex<double> rs = (cos_i - n * cos_t) / (cos_i + n * cos_t);
  const std::complex<double> rp = (n * cos_i - cos_t) / (n * cos_i + cos_t);
  return 0.5 * (std::norm(rs) + std::norm(rp));
}

TEST(BsdfFresnel, DielectricNormalIncidenceAndSymmetry) {
  for (auto [n1, n2] : {std::pair{1.0f, 1.5f}, std::pair{1.000277f, 1.5046f}, std::pair{1.3f, 1.8f}}) {
    const float r0 = (n1 - n2) / (n1 + n2);
    EXPECT_NEAR(FresnelDielectric(1.0f, n1, n2), r0 * r0, 1e-6f);
    EXPECT_NEAR(FresnelDielectric(-1.0f, n1, n2), r0 * r0, 1e-6f);  // from inside
    for (double c : {0.9, 0.5, 0.2}) EXPECT_NEAR(FresnelDielectric(float(c), n1, n2), ComplexFresnel(c, n2 / n1), 1e-5);
  }
  EXPECT_EQ(FresnelDielectric(0.7f, 1.2f, 1.2f), 0.0f);  // index-matched: no interface
  EXPECT_NEAR(FresnelDielectric(0.0f, 1.0f, 1.5f), 1.0f, 1e-6f);  // grazing
}

TEST(BsdfFresnel, TotalInternalReflectionBeyondTheCriticalAngle) {
  const double critical = std::asin(1 / 1.5) * 180 / kPiD;  // 41.8 degrees
  const Bsdf glass = Dielectric(1.5f, 1.0f);
  for (double theta : {critical + 0.5, 60.0, 89.0}) {
    const Vec3 inside = -FromAngle(theta, 40);  // wi.z < 0: the incident ray travels in the glass
    EXPECT_EQ(FresnelDielectric(inside.z, 1.0f, 1.5f), 1.0f) << theta;
    for (float u : {0.0f, 0.5f, 0.999f}) {
      BsdfSample s;
      ASSERT_TRUE(glass.Sample(inside, Vec2(u, 0.5f), Vec2(), &s));
      EXPECT_TRUE(s.delta);
      EXPECT_LT(s.wo.z, 0.0f);  // reflected back into the glass
      EXPECT_EQ(s.weight, Vec3(1.0f));
      EXPECT_EQ(s.eta, 1.0f);
    }
  }
  // Just inside the critical angle light still gets out.
  EXPECT_LT(FresnelDielectric(-float(std::cos((critical - 1) * kPiD / 180)), 1.0f, 1.5f), 1.0f);
}

TEST(BsdfFresnel, DielectricRefractionObeysSnellAndScalesRadiance) {
  const Bsdf glass = Dielectric(1.5f, 1.0f);
  for (double theta : {0.0, 20.0, 60.0, 85.0})
    for (bool from_inside : {false, true}) {
      if (from_inside && theta > 40) continue;  // TIR
      Vec3 wi = FromAngle(theta, 70);
      if (from_inside) wi.z = -wi.z;
      const float f = FresnelDielectric(wi.z, 1.0f, 1.5f);
      BsdfSample s;
      ASSERT_TRUE(glass.Sample(wi, Vec2(std::min(0.999f, f + 0.01f), 0.5f), Vec2(), &s));  // u > F: refract
      const float eta_i = from_inside ? 1.5f : 1.0f, eta_t = from_inside ? 1.0f : 1.5f;
      EXPECT_TRUE(s.delta);
      EXPECT_LT(s.wo.z * wi.z, 0.0f);  // crossed the interface
      EXPECT_NEAR(Length(s.wo), 1.0f, 1e-5f);
      const float sin_i = std::sqrt(wi.x * wi.x + wi.y * wi.y), sin_t = std::sqrt(s.wo.x * s.wo.x + s.wo.y * s.wo.y);
      EXPECT_NEAR(eta_i * sin_i, eta_t * sin_t, 1e-5f);
      if (sin_i > 0) {
        EXPECT_NEAR(Dot(Vec3(wi.x, wi.y, 0), Vec3(s.wo.x, s.wo.y, 0)), -sin_i * sin_t, 1e-5f);  // opposite azimuth
      }
      EXPECT_NEAR(s.weight.x, (eta_i / eta_t) * (eta_i / eta_t), 1e-6f);
      EXPECT_NEAR(s.eta, eta_t / eta_i, 1e-6f);
      EXPECT_NEAR(s.pdf, 1 - f, 1e-6f);
      // The path tracer's roulette undoes the radiance scaling: weight·eta² = 1.
      EXPECT_NEAR(s.weight.x * s.eta * s.eta, 1.0f, 1e-5f);
      // u < F reflects with weight 1.
      if (f > 0.001f) {
        ASSERT_TRUE(glass.Sample(wi, Vec2(0.5f * f, 0.5f), Vec2(), &s));
        EXPECT_EQ(s.weight, Vec3(1.0f));
        EXPECT_NEAR(s.pdf, f, 1e-6f);
        EXPECT_NEAR(Length(s.wo - Vec3(-wi.x, -wi.y, wi.z)), 0.0f, 1e-6f);
      }
    }
}

TEST(BsdfFresnel, ReflectionProbabilityMatchesFresnelStatistically) {
  // The discrete χ² test of reflect/refract counts, and a direct binomial z-test at an angle
  // where F is large enough to measure well.
  const Bsdf glass = Dielectric(1.5046f, 1.000277f);
  SamplingChi2Options options;
  options.sample_count = 200000;
  options.seed = 21;
  options.level = SidakLevel(0.01, 6);
  int index = 0;
  for (double theta : {0.0, 50.0, 80.0}) {
    for (bool inside : {false, true}) {
      Vec3 wi = FromAngle(theta, 15);
      if (inside) wi.z = -wi.z;
      options.stream = uint64_t(index++);
      const Chi2Result r = Chi2TestBsdf(glass, wi, options);
      EXPECT_TRUE(r.passed) << theta << (inside ? " inside" : "") << ": " << r.Summary();
    }
  }
  const Vec3 wi = FromAngle(75);
  const double f = FresnelDielectric(wi.z, 1.000277f, 1.5046f);
  const uint64_t n = 200000;
  uint64_t reflected = 0;
  for (uint64_t k = 0; k < n; ++k) {
    Pcg32 rng = SampleRng(22, 0, k);
    const float u0 = rng.NextFloat();
    BsdfSample s;
    ASSERT_TRUE(glass.Sample(wi, Vec2(u0, rng.NextFloat()), Vec2(), &s));
    reflected += s.wo.z > 0;
  }
  const double z = (double(reflected) - f * n) / std::sqrt(n * f * (1 - f));
  EXPECT_LT(std::fabs(z), 3.9) << "reflected " << reflected << " of " << n << ", F = " << f;  // two-sided 1e-4

  // The discrete test must catch a wrong split: glass whose Sample uses another index.
  Chi2Table wrong(2, 1, 0, 2, 0, 1);
  const Bsdf other = Dielectric(1.7f, 1.0f);
  for (uint64_t k = 0; k < n; ++k) {
    Pcg32 rng = SampleRng(23, 0, k);
    const float u0 = rng.NextFloat();
    BsdfSample s;
    other.Sample(wi, Vec2(u0, rng.NextFloat()), Vec2(), &s);
    wrong.Add(s.wo.z > 0 ? 0.5 : 1.5, 0.5);
  }
  wrong.mutable_expected() = {f * n, (1 - f) * n};
  EXPECT_FALSE(wrong.Test(double(n), 5, 0.01).passed);
}

TEST(BsdfFresnel, MirrorPassesTheDiscreteTest) {
  SamplingChi2Options options;
  options.sample_count = 20000;
  EXPECT_TRUE(Chi2TestBsdf(Mirror(), FromAngle(33, 70), options).passed);
}

TEST(BsdfFresnel, ConductorMatchesComplexFresnel) {
  const Vec3 eta(0.2f, 0.92f, 1.1f), k(3.9f, 2.45f, 2.14f);
  for (double c : {1.0, 0.8, 0.5, 0.2, 0.05})
    for (int ch = 0; ch < 3; ++ch)
      EXPECT_NEAR(FresnelConductor(float(c), eta[ch], k[ch]), ComplexFresnel(c, {eta[ch], k[ch]}), 2e-5)
          << c << " " << ch;
  // Normal incidence: ((η−1)² + k²)/((η+1)² + k²).
  const float n0 = ((0.2f - 1) * (0.2f - 1) + 3.9f * 3.9f) / ((0.2f + 1) * (0.2f + 1) + 3.9f * 3.9f);
  EXPECT_NEAR(FresnelConductor(1.0f, 0.2f, 3.9f), n0, 1e-6f);
  EXPECT_NEAR(FresnelConductor(0.0f, 0.2f, 3.9f), 1.0f, 1e-6f);
  // k = 0 is a dielectric seen from outside.
  EXPECT_NEAR(FresnelConductor(0.6f, 1.5f, 0.0f), FresnelDielectric(0.6f, 1.0f, 1.5f), 1e-5f);
  EXPECT_NEAR(Conductor(0.3f).Albedo(Vec2()).x, FresnelConductor(1.0f, 0.2f, 3.9f), 1e-6f);
}

TEST(BsdfConductor, PerfectReflectorLosesOnlyMaskedEnergy) {
  // With F ≈ 1 (huge k), Sample's weight is G2/G1 <= 1: a white furnace keeps at most what
  // arrives, and nearly all of it at normal incidence on a fairly smooth surface (GGX's long
  // tail still loses about 1% to shadowing at alpha 0.1).
  const Bsdf white = Conductor(0.1f, Vec3(1.0f), Vec3(1e4f));
  RunningStats stats;
  for (uint64_t k = 0; k < 50000; ++k) {
    Pcg32 rng = SampleRng(30, 0, k);
    const float u0 = rng.NextFloat();
    BsdfSample s;
    const double w = white.Sample(FromAngle(0), Vec2(u0, rng.NextFloat()), Vec2(), &s) ? s.weight.x : 0.0;
    ASSERT_LE(w, 1.0 + 1e-5);
    stats.Add(w);
  }
  EXPECT_GT(stats.mean, 0.98);
  // The directional albedo by quadrature of Eval·cos agrees with the mean weight at a rough,
  // oblique setting where masking loses several percent.
  const Bsdf rough = Conductor(0.8f, Vec3(1.0f), Vec3(1e4f));
  const Vec3 wi = FromAngle(70);
  const double albedo = AdaptiveSimpson2D(
      [&](double ct, double phi) {
        const Vec3 wo = CosThetaPhiToDirection(ct, phi);
        return double(rough.Eval(wi, wo, Vec2()).x) * ct;
      },
      0, 0, 1, 2 * kPiD, 1e-7, 12);
  RunningStats r;
  for (uint64_t k = 0; k < 100000; ++k) {
    Pcg32 rng = SampleRng(31, 0, k);
    const float u0 = rng.NextFloat();
    BsdfSample s;
    r.Add(rough.Sample(wi, Vec2(u0, rng.NextFloat()), Vec2(), &s) ? s.weight.x : 0.0);
  }
  EXPECT_LT(albedo, 0.97);
  EXPECT_NEAR(r.mean, albedo, 4 * std::sqrt(r.Variance() / 100000) + 1e-4);
}

}  // namespace
}  // namespace lanes
