// Mitsuba 3's smooth dielectric family and smooth plastic (render/materials: dielectric with
// its specular factors, thindielectric, plastic): sampling against the claimed lobe
// probabilities and densities (χ²), energy, reciprocity, and values at fixed directions
// against Mitsuba's formulas evaluated here, independently, in double precision.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "core/warp.h"
#include "harness/chi2.h"
#include "harness/sampling_chi2.h"
#include "harness/statistics.h"
#include "render/materials/bsdf.h"
#include "render/materials/relative_fresnel.h"

namespace lanes {
namespace {

constexpr double kPiD = 3.14159265358979323846;

/// The exact unpolarised Fresnel reflectance for light in a medium of index n_i meeting one of
/// index n_t at incidence cosine cos_i in [0, 1] (Born & Wolf §1.5), in double precision.
double RefFresnel(double cos_i, double n_i, double n_t) {
  const double sin_t = n_i / n_t * std::sqrt(std::max(0.0, 1 - cos_i * cos_i));
  if (sin_t >= 1) return 1;
  const double cos_t = std::sqrt(1 - sin_t * sin_t);
  const double rs = (n_i * cos_i - n_t * cos_t) / (n_i * cos_i + n_t * cos_t);
  const double rp = (n_t * cos_i - n_i * cos_t) / (n_t * cos_i + n_i * cos_t);
  return 0.5 * (rs * rs + rp * rp);
}

/// Hemispherical average 2∫F(μ)μ dμ of RefFresnel, by the midpoint rule.
double RefDiffuseFresnel(double n_i, double n_t) {
  const int n = 20000;
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    const double mu = (k + 0.5) / n;
    sum += RefFresnel(mu, n_i, n_t) * mu;
  }
  return 2 * sum / n;
}

Vec3 FromAngle(double theta_deg, double phi_deg = 0) {
  const double t = theta_deg * kPiD / 180, p = phi_deg * kPiD / 180;
  return Vec3(float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)), float(std::cos(t)));
}

Bsdf Make(BsdfType type, float int_ior, float ext_ior) {
  Bsdf b;
  b.type = type;
  b.int_ior = int_ior;
  b.ext_ior = ext_ior;
  return b;
}
Bsdf Plastic(float int_ior, float ext_ior, Vec3 diffuse, Vec3 specular = Vec3(1.0f), bool nonlinear = false) {
  Bsdf b = Make(BsdfType::kPlastic, int_ior, ext_ior);
  b.diffuse_reflectance = TextureParam(diffuse);
  b.specular_reflectance = TextureParam(specular);
  b.nonlinear = nonlinear;
  return b;
}

/// The IOR pairs (interior, exterior) every family is tested at: water, glass, diamond, and
/// an exterior denser than the interior.
constexpr float kIors[][2] = {{1.33f, 1.000277f}, {1.5f, 1.0f}, {2.4f, 1.0f}, {1.0f, 1.5f}};

/// A delta outcome the sampler may produce, with the probability it should have.
struct DeltaOutcome {
  Vec3 wo;
  double probability;
};

/// χ² of a BSDF with delta lobes (each an expected direction and probability) and possibly a
/// density (Pdf, over the remaining probability): delta samples are counted per outcome, the
/// others in (cos θ, φ) cells against ∫Pdf. Samples matching no outcome are stray.
Chi2Result MixedChi2(const Bsdf& b, Vec3 wi, const std::vector<DeltaOutcome>& outcomes, uint64_t n, uint64_t stream,
                     double level) {
  Chi2Table table(10, 20, -1, 1, 0, 2 * kPiD);
  std::vector<double> delta_counts(outcomes.size() + 1, 0.0);  // the last: stray delta samples
  for (uint64_t k = 0; k < n; ++k) {
    Pcg32 rng = SampleRng(17, stream, k);
    const float u0 = rng.NextFloat();
    BsdfSample s;
    if (!b.Sample(wi, Vec2(u0, rng.NextFloat()), Vec2(), &s)) continue;
    if (!s.delta) {
      const Vec2 c = DirectionToCosThetaPhi(s.wo);
      table.Add(c.x, c.y);
      continue;
    }
    size_t which = outcomes.size();
    for (size_t i = 0; i < outcomes.size(); ++i)
      if (Length(s.wo - outcomes[i].wo) < 1e-4f) which = i;
    delta_counts[which] += 1;
  }
  std::vector<double> observed = table.observed(), expected;
  if (!b.IsDelta()) {
    table.IntegrateExpected([&](double ct, double phi) { return double(b.Pdf(wi, CosThetaPhiToDirection(ct, phi))); },
                            double(n));
    expected = table.expected();
  } else {
    expected.assign(observed.size(), 0.0);
  }
  for (size_t i = 0; i <= outcomes.size(); ++i) {
    observed.push_back(delta_counts[i]);
    expected.push_back(i < outcomes.size() ? outcomes[i].probability * double(n) : 0.0);
  }
  return PearsonChi2(observed, expected, double(n), 5, level);
}

Vec3 Reflected(Vec3 wi) { return Vec3(-wi.x, -wi.y, wi.z); }

TEST(RelativeFresnel, MatchesTheExactEquationsFromBothSides) {
  for (const auto& ior : kIors)
    for (double theta : {0.0, 20.0, 45.0, 70.0, 89.0}) {
      const double eta = double(ior[0]) / ior[1], c = std::cos(theta * kPiD / 180);
      const RelativeFresnel out = FresnelRelative(float(c), float(eta));
      EXPECT_NEAR(out.r, RefFresnel(c, ior[1], ior[0]), 2e-6) << eta << " " << theta;
      const RelativeFresnel in = FresnelRelative(float(-c), float(eta));
      EXPECT_NEAR(in.r, RefFresnel(c, ior[0], ior[1]), 2e-6) << eta << " " << theta;
      EXPECT_FLOAT_EQ(out.eta_it, float(eta));
      EXPECT_FLOAT_EQ(in.eta_ti, float(eta));
      if (out.r < 1) {  // Snell: sin θt = sin θi / η, on the far side
        EXPECT_LT(out.cos_t, 0.0f);
        EXPECT_NEAR(1 - out.cos_t * out.cos_t, (1 - c * c) / (eta * eta), 1e-5);
      }
    }
  EXPECT_EQ(FresnelRelativeR(0.3f, 1.0f), 0.0f);  // index-matched
  EXPECT_EQ(FresnelRelativeR(0.0f, 1.5f), 1.0f);  // grazing
}

TEST(RelativeFresnel, DiffuseReflectanceFitsTheHemisphericalAverage) {
  // Mitsuba's fits are good to about 0.6% for relative indices up to 2 (their stated accuracy);
  // the hemispherical average is integrated here.
  for (double n : {1.1, 1.33, 1.5, 2.0}) {
    EXPECT_NEAR(FresnelDiffuseReflectance(float(n)), RefDiffuseFresnel(1, n), 0.006 * RefDiffuseFresnel(1, n)) << n;
    EXPECT_NEAR(FresnelDiffuseReflectance(float(1 / n)), RefDiffuseFresnel(n, 1), 0.006 * RefDiffuseFresnel(n, 1)) << n;
  }
}

TEST(SmoothDielectric, ReflectRefractSplitMatchesFresnelFromBothSides) {
  SamplingChi2Options options;
  options.seed = 5;
  options.level = SidakLevel(0.01, 4 * 8);
  int stream = 0;
  for (const auto& ior : kIors)
    for (double theta : {5.0, 40.0, 70.0, 85.0, 95.0, 120.0, 150.0, 175.0}) {
      options.stream = uint64_t(stream++);
      const Chi2Result r = Chi2TestBsdf(Make(BsdfType::kDielectric, ior[0], ior[1]), FromAngle(theta, 30), options);
      EXPECT_TRUE(r.passed) << ior[0] << "/" << ior[1] << " at " << theta << ": " << r.Summary();
    }
}

TEST(SmoothDielectric, ReflectedPlusTransmittedIsOneAndFactorsScaleTheLobes) {
  for (const auto& ior : kIors)
    for (double theta : {0.0, 30.0, 60.0, 89.0, 100.0, 135.0, 179.0}) {
      const Vec3 wi = FromAngle(theta, 70);
      Bsdf b = Make(BsdfType::kDielectric, ior[0], ior[1]);
      // Σ over the lobes of probability × weight, the transmission's radiance scaling undone.
      double energy = 0;
      Vec3 first_wo(0.0f);
      for (float u : {0.0f, 0x1.fffffep-1f}) {
        BsdfSample s;
        ASSERT_TRUE(b.Sample(wi, Vec2(u, 0.5f), Vec2(), &s));
        EXPECT_TRUE(s.delta);
        const bool refracted = s.wo.z * wi.z < 0;
        const double n_i = wi.z > 0 ? ior[1] : ior[0], n_t = wi.z > 0 ? ior[0] : ior[1];
        EXPECT_FLOAT_EQ(s.eta, refracted ? float(n_t / n_i) : 1.0f);
        // In radiance mode a refraction scales radiance by (ηi/ηt)² = 1/eta²; undone, it is 1.
        EXPECT_NEAR(s.weight.x * s.eta * s.eta, 1.0, 1e-5);
        const double r = RefFresnel(std::fabs(wi.z), n_i, n_t);
        EXPECT_NEAR(s.pdf, refracted ? 1 - r : r, 1e-5);
        if (u > 0 && s.wo == first_wo) break;  // total internal reflection: one lobe
        first_wo = s.wo;
        energy += double(s.pdf) * s.weight.x * s.eta * s.eta;
      }
      EXPECT_NEAR(energy, 1.0, 1e-5) << ior[0] << "/" << ior[1] << " at " << theta;
      b.specular_reflectance = TextureParam(Vec3(0.2f, 0.5f, 0.9f));
      b.specular_transmittance = TextureParam(Vec3(0.7f, 0.3f, 0.1f));
      for (float u : {0.0f, 0x1.fffffep-1f}) {
        BsdfSample s;
        ASSERT_TRUE(b.Sample(wi, Vec2(u, 0.5f), Vec2(), &s));
        const Vec3 factor = s.wo.z * wi.z < 0 ? Vec3(0.7f, 0.3f, 0.1f) * (1 / (s.eta * s.eta)) : Vec3(0.2f, 0.5f, 0.9f);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.weight[c], factor[c], 1e-6f);
      }
    }
}

/// Mitsuba's thin-slab reflectance 2R/(1 + R) at |cos θ| = c, here from the exact equations.
double RefThinReflectance(double c, double int_ior, double ext_ior) {
  const double r = RefFresnel(c, ext_ior, int_ior);
  return 2 * r / (1 + r);
}

TEST(ThinDielectric, SplitMatchesTheThinSlabReflectanceFromBothSides) {
  const double angles[] = {0.0, 40.0, 75.0, 88.0, 100.0, 150.0};
  const double level = SidakLevel(0.01, int(std::size(kIors) * std::size(angles)));
  uint64_t stream = 0;
  for (const auto& ior : kIors)
    for (double theta : angles) {
      const Vec3 wi = FromAngle(theta, 200);
      const double r = RefThinReflectance(std::fabs(wi.z), ior[0], ior[1]);
      const Bsdf b = Make(BsdfType::kThinDielectric, ior[0], ior[1]);
      const Chi2Result res = MixedChi2(b, wi, {{Reflected(wi), r}, {-wi, 1 - r}}, 100000, stream++, level);
      EXPECT_TRUE(res.passed) << ior[0] << "/" << ior[1] << " at " << theta << ": " << res.Summary();
    }
}

TEST(ThinDielectric, EnergyIsConservedAndTransmissionIsUndeflected) {
  for (const auto& ior : kIors)
    for (double theta : {0.0, 45.0, 80.0, 130.0}) {
      const Vec3 wi = FromAngle(theta, 20);
      Bsdf b = Make(BsdfType::kThinDielectric, ior[0], ior[1]);
      b.specular_transmittance = TextureParam(Vec3(0.5f, 0.25f, 1.0f));
      BsdfSample reflect, through;
      ASSERT_TRUE(b.Sample(wi, Vec2(0.0f, 0.3f), Vec2(), &reflect));
      ASSERT_TRUE(b.Sample(wi, Vec2(0x1.fffffep-1f, 0.3f), Vec2(), &through));
      const double r = RefThinReflectance(std::fabs(wi.z), ior[0], ior[1]);
      EXPECT_NEAR(reflect.pdf, r, 1e-6);
      EXPECT_EQ(reflect.weight, Vec3(1.0f));
      EXPECT_EQ(reflect.wo, Reflected(wi));
      if (r == 1) {  // a pane less dense than its surroundings reflects all beyond the critical angle
        EXPECT_EQ(through.wo, Reflected(wi));
        continue;
      }
      EXPECT_NEAR(through.pdf, 1 - r, 1e-6);
      EXPECT_NEAR(reflect.pdf + through.pdf, 1.0, 1e-6);  // with specular_* = 1, R + T = 1
      EXPECT_EQ(through.wo, -wi);
      EXPECT_EQ(through.eta, 1.0f);  // nothing refracts: no radiance scaling
      EXPECT_EQ(through.weight, Vec3(0.5f, 0.25f, 1.0f));
      EXPECT_TRUE(reflect.delta && through.delta);
    }
  EXPECT_TRUE(Make(BsdfType::kThinDielectric, 1.5f, 1.0f).IsDelta());
}

/// Mitsuba's smooth-plastic lobes for wi, wo above the surface, from its documented model:
/// the specular probability and f(wi, wo) (without the cosine), in double precision.
struct RefPlastic {
  double p_specular;
  Vec3 f;
};
RefPlastic RefPlasticLobes(double int_ior, double ext_ior, Vec3 rho, Vec3 spec, bool nonlinear, Vec3 wi, Vec3 wo) {
  const double eta = int_ior / ext_ior;
  const double f_i = RefFresnel(wi.z, ext_ior, int_ior), f_o = RefFresnel(wo.z, ext_ior, int_ior);
  const double s = (spec.x + spec.y + spec.z) / 3.0, d = (rho.x + rho.y + rho.z) / 3.0;
  const double w = s / (s + d);
  RefPlastic out;
  out.p_specular = f_i * w / (f_i * w + (1 - f_i) * (1 - w));
  const double fdr = FresnelDiffuseReflectance(float(1 / eta));  // Mitsuba's fit, tested above
  for (int c = 0; c < 3; ++c) {
    const double base = rho[c] / (1 - (nonlinear ? rho[c] * fdr : fdr));
    out.f[c] = float(base * (1 - f_i) * (1 - f_o) / (eta * eta * kPiD));
  }
  return out;
}

TEST(Plastic, EvalPdfAndSpecularWeightMatchMitsubasModel) {
  const Vec3 rho(0.8f, 0.3f, 0.1f), spec(0.9f, 0.6f, 0.3f);
  for (const auto& ior : kIors)
    for (bool nonlinear : {false, true})
      for (double theta_i : {0.0, 35.0, 80.0})
        for (double theta_o : {10.0, 60.0, 85.0}) {
          const Bsdf b = Plastic(ior[0], ior[1], rho, spec, nonlinear);
          const Vec3 wi = FromAngle(theta_i, 15), wo = FromAngle(theta_o, 250);
          const RefPlastic ref = RefPlasticLobes(ior[0], ior[1], rho, spec, nonlinear, wi, wo);
          const Vec3 f = b.Eval(wi, wo, Vec2());
          for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], ref.f[c], 2e-5 * std::max(1.0f, ref.f[c]));
          EXPECT_NEAR(b.Pdf(wi, wo), (1 - ref.p_specular) * wo.z / kPiD, 2e-6);
          BsdfSample s;
          ASSERT_TRUE(b.Sample(wi, Vec2(0.0f, 0.5f), Vec2(), &s));
          ASSERT_TRUE(s.delta);
          EXPECT_EQ(s.wo, Reflected(wi));
          EXPECT_NEAR(s.pdf, ref.p_specular, 2e-6);
          const double f_i = RefFresnel(wi.z, ior[1], ior[0]);
          for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.weight[c], spec[c] * f_i / ref.p_specular, 2e-5);
        }
}

TEST(Plastic, SamplingMatchesItsLobesAndDensity) {
  const struct {
    Vec3 rho, spec;
  } colours[] = {{Vec3(0.5f), Vec3(1.0f)}, {Vec3(0.9f, 0.2f, 0.1f), Vec3(0.3f)}};
  const double angles[] = {5.0, 45.0, 80.0};
  const double level = SidakLevel(0.01, int(std::size(kIors) * std::size(colours) * std::size(angles)));
  uint64_t stream = 100;
  for (const auto& ior : kIors)
    for (const auto& c : colours)
      for (double theta : angles) {
        const Vec3 wi = FromAngle(theta, 40);
        const Bsdf b = Plastic(ior[0], ior[1], c.rho, c.spec);
        const double p = RefPlasticLobes(ior[0], ior[1], c.rho, c.spec, false, wi, wi).p_specular;
        const Chi2Result r = MixedChi2(b, wi, {{Reflected(wi), p}}, 200000, stream++, level);
        EXPECT_TRUE(r.passed) << ior[0] << "/" << ior[1] << " at " << theta << ": " << r.Summary();
      }
  // Nothing is sampled from below a one-sided plastic.
  BsdfSample s;
  EXPECT_FALSE(Plastic(1.5f, 1.0f, Vec3(0.5f)).Sample(FromAngle(120), Vec2(0.5f, 0.5f), Vec2(), &s));
}

TEST(Plastic, AMisstatedSpecularProbabilityIsDetected) {
  // The negative control: the right sampler against a 20% larger specular probability.
  const Vec3 wi = FromAngle(60);
  const Bsdf b = Plastic(1.5f, 1.0f, Vec3(0.5f));
  const double p = RefPlasticLobes(1.5, 1.0, Vec3(0.5f), Vec3(1.0f), false, wi, wi).p_specular;
  EXPECT_FALSE(MixedChi2(b, wi, {{Reflected(wi), 1.2 * p}}, 200000, 7, 0.01).passed);
}

TEST(Plastic, ReciprocalAndZeroBelowTheSurface) {
  for (bool nonlinear : {false, true}) {
    const Bsdf b = Plastic(1.7f, 1.1f, Vec3(0.6f, 0.4f, 0.9f), Vec3(1.0f), nonlinear);
    for (uint64_t k = 0; k < 300; ++k) {
      Pcg32 rng = SampleRng(4, 0, k);
      const float a = rng.NextFloat(), c = rng.NextFloat(), d = rng.NextFloat(), e = rng.NextFloat();
      const Vec3 wi = SquareToUniformSphere(Vec2(a, c)), wo = SquareToUniformSphere(Vec2(d, e));
      const Vec3 f1 = b.Eval(wi, wo, Vec2()), f2 = b.Eval(wo, wi, Vec2());
      for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(f1[ch], f2[ch], 1e-6f);
      if (wi.z <= 0 || wo.z <= 0) {
        EXPECT_EQ(f1, Vec3(0.0f));
        EXPECT_EQ(b.Pdf(wi, wo), 0.0f);
      }
    }
  }
}

/// The mean sampling weight (the albedo for wi) over n stratified samples.
Vec3 MeanWeight(const Bsdf& b, Vec3 wi, int n) {
  Vec3 sum(0.0f);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      BsdfSample s;
      if (b.Sample(wi, Vec2((i + 0.5f) / n, (j + 0.5f) / n), Vec2(), &s)) sum += s.weight;
    }
  return sum * (1.0f / float(n * n));
}

TEST(Plastic, AlbedoIsTheCoatReflectionPlusTheEscapedDiffuseLight) {
  // Reflected energy: F(θi)·s + ρ/(1 − Fdr_int[ρ]) · (1 − F(θi)) · (1 − Fdr_ext)/η², where
  // 1 − Fdr_ext is the hemispherical transmittance out through the coat (integrated here).
  // For a white base the internal bounces return everything (η²(1 − Fdr_int) = 1 − Fdr_ext),
  // so the albedo is 1 up to the accuracy of Mitsuba's Fdr fit.
  for (const auto& ior : {kIors[0], kIors[1]})
    for (bool nonlinear : {false, true})
      for (double rho : {1.0, 0.4})
        for (double theta : {0.0, 50.0, 80.0}) {
          const Vec3 wi = FromAngle(theta, 10);
          const Bsdf b = Plastic(ior[0], ior[1], Vec3(float(rho)), Vec3(1.0f), nonlinear);
          const double eta = double(ior[0]) / ior[1], f_i = RefFresnel(wi.z, ior[1], ior[0]);
          const double fdr = FresnelDiffuseReflectance(float(1 / eta));
          const double escaped = (1 - RefDiffuseFresnel(ior[1], ior[0])) / (eta * eta);
          const double expected = f_i + rho / (1 - (nonlinear ? rho * fdr : fdr)) * (1 - f_i) * escaped;
          const Vec3 albedo = MeanWeight(b, wi, 400);
          EXPECT_NEAR(albedo.y, expected, 2e-3) << ior[0] << " " << nonlinear << " " << rho << " " << theta;
          if (rho == 1.0) {
            EXPECT_NEAR(albedo.y, 1.0, 0.01);
          }
        }
}

TEST(Plastic, AlbedoIsTheDiffuseReflectance) {
  Bsdf b = Plastic(1.5f, 1.0f, Vec3(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(b.Albedo(TexturePoint()), Vec3(0.1f, 0.2f, 0.3f));
  EXPECT_FALSE(b.IsDelta());
  EXPECT_STREQ(BsdfTypeName(BsdfType::kPlastic), "plastic");
  EXPECT_STREQ(BsdfTypeName(BsdfType::kThinDielectric), "thindielectric");
}

}  // namespace
}  // namespace lanes
