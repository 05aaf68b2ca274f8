// Mitsuba 3's roughdielectric and roughplastic (render/materials): sampling against the pdf
// (χ², both sides of the dielectric), the sample weight against Eval·|cos|/Pdf, energy,
// reciprocity (with the η² of radiance transport across the interface), values at fixed
// directions against Mitsuba's formulas written out here in double precision, and the rough
// plastic's precomputed coat terms against the rough dielectric's own transmission.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/warp.h"
#include "harness/sampling_chi2.h"
#include "harness/statistics.h"
#include "render/materials/bsdf.h"
#include "render/materials/rough_plastic_terms.h"

namespace lanes {
namespace {

constexpr double kPiD = 3.14159265358979323846;

Vec3 FromAngle(double theta_deg, double phi_deg = 0) {
  const double t = theta_deg * kPiD / 180, p = phi_deg * kPiD / 180;
  return Vec3(float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)), float(std::cos(t)));
}

Bsdf RoughDielectric(MicrofacetType type, float alpha, float int_ior, float ext_ior, bool visible = true,
                     float alpha_v = -1) {
  Bsdf b;
  b.type = BsdfType::kRoughDielectric;
  b.distribution = type;
  b.alpha_u = TextureParam(alpha);
  b.alpha_v = TextureParam(alpha_v < 0 ? alpha : alpha_v);
  b.sample_visible = visible;
  b.int_ior = int_ior;
  b.ext_ior = ext_ior;
  return b;
}

Bsdf RoughPlastic(MicrofacetType type, float alpha, float int_ior, float ext_ior, Vec3 rho, bool nonlinear = false) {
  Bsdf b;
  b.type = BsdfType::kRoughPlastic;
  b.distribution = type;
  b.alpha_u = b.alpha_v = TextureParam(alpha);
  b.int_ior = int_ior;
  b.ext_ior = ext_ior;
  b.diffuse_reflectance = TextureParam(rho);
  b.nonlinear = nonlinear;
  PrepareRoughPlastic(&b);
  return b;
}

std::string Describe(const Bsdf& b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s %s alpha %g/%g ior %g/%g visible %d", BsdfTypeName(b.type),
                b.distribution == MicrofacetType::kGgx ? "ggx" : "beckmann", b.alpha_u.value.x, b.alpha_v.value.x,
                b.int_ior, b.ext_ior, int(b.sample_visible));
  return buf;
}

constexpr float kIors[][2] = {{1.33f, 1.000277f}, {1.5f, 1.0f}, {2.4f, 1.0f}, {1.0f, 1.5f}};
constexpr float kAlphas[] = {0.05f, 0.3f, 1.0f};
constexpr MicrofacetType kTypes[] = {MicrofacetType::kBeckmann, MicrofacetType::kGgx};

/// A unit direction from two uniform numbers, on the whole sphere.
Vec3 RandomDirection(uint64_t seed, uint64_t k) {
  Pcg32 rng = SampleRng(seed, 0, k);
  const float a = rng.NextFloat();
  return SquareToUniformSphere(Vec2(a, rng.NextFloat()));
}

/// Runs Chi2TestBsdf for every BSDF at every incidence (φ = 35°), Šidák-corrected.
void ExpectSamplingMatchesPdf(const std::vector<Bsdf>& bsdfs, std::initializer_list<double> angles, uint64_t seed) {
  SamplingChi2Options options;
  options.sample_count = 120000;
  options.seed = seed;
  options.level = SidakLevel(0.01, int(bsdfs.size() * angles.size()));
  int index = 0;
  for (const Bsdf& b : bsdfs)
    for (double theta : angles) {
      options.stream = uint64_t(index++);
      // Beckmann's narrowest lobes (α = 0.05, a few degrees, near the pole for wi near the
      // normal) fall between the quadrature's first points of 10 × 20 cells; in 80 × 160 cells
      // the expected counts see them.
      options.resolution = b.distribution == MicrofacetType::kBeckmann && b.alpha_u.value.x < 0.1f ? 80 : 10;
      const Chi2Result r = Chi2TestBsdf(b, FromAngle(theta, 35), options);
      EXPECT_TRUE(r.passed) << Describe(b) << " at " << theta << ": " << r.Summary();
    }
}

TEST(RoughDielectric, SamplingMatchesPdfFromBothSides) {
  std::vector<Bsdf> bsdfs;
  for (MicrofacetType t : kTypes)
    for (float a : kAlphas)
      for (const auto& ior : kIors) bsdfs.push_back(RoughDielectric(t, a, ior[0], ior[1]));
  // Sampling all normals (Walter's widened D), and an anisotropic surface.
  bsdfs.push_back(RoughDielectric(MicrofacetType::kBeckmann, 0.3f, 1.5f, 1.0f, /*visible=*/false));
  bsdfs.push_back(RoughDielectric(MicrofacetType::kGgx, 0.6f, 1.0f, 1.5f, /*visible=*/false));
  bsdfs.push_back(RoughDielectric(MicrofacetType::kGgx, 0.1f, 1.5f, 1.0f, true, 0.5f));
  ExpectSamplingMatchesPdf(bsdfs, {25.0, 80.0, 150.0}, 21);
}

TEST(RoughDielectric, AWrongIorInThePdfIsDetected) {
  // The negative control: samples of one IOR against the density of another.
  const Bsdf sampler = RoughDielectric(MicrofacetType::kGgx, 0.3f, 1.5f, 1.0f);
  const Bsdf claimed = RoughDielectric(MicrofacetType::kGgx, 0.3f, 1.7f, 1.0f);
  const Vec3 wi = FromAngle(40);
  const int res = 10;
  Chi2Table table(res, 2 * res, -1, 1, 0, 2 * kPiD);
  const uint64_t n = 200000;
  for (uint64_t k = 0; k < n; ++k) {
    Pcg32 rng = SampleRng(3, 0, k);
    const float u0 = rng.NextFloat();
    BsdfSample s;
    if (!sampler.Sample(wi, Vec2(u0, rng.NextFloat()), Vec2(), &s)) continue;
    const Vec2 c = DirectionToCosThetaPhi(s.wo);
    table.Add(c.x, c.y);
  }
  table.IntegrateExpected([&](double ct, double phi) { return double(claimed.Pdf(wi, CosThetaPhiToDirection(ct, phi))); },
                          double(n));
  EXPECT_FALSE(table.Test(double(n), 5, 0.01).passed);
}

TEST(RoughDielectric, WeightIsEvalCosOverPdfAndEtaIsSet) {
  for (bool visible : {true, false})
    for (MicrofacetType t : kTypes)
      for (const auto& ior : kIors) {
        const Bsdf b = RoughDielectric(t, 0.4f, ior[0], ior[1], visible);
        for (double theta : {10.0, 60.0, 130.0, 175.0}) {
          const Vec3 wi = FromAngle(theta, 20);
          for (uint64_t k = 0; k < 500; ++k) {
            Pcg32 rng = SampleRng(9, uint64_t(theta), k);
            const float u0 = rng.NextFloat();
            BsdfSample s;
            if (!b.Sample(wi, Vec2(u0, rng.NextFloat()), Vec2(), &s)) continue;
            EXPECT_FALSE(s.delta);
            const bool refracted = s.wo.z * wi.z < 0;
            const float n_i = wi.z > 0 ? ior[1] : ior[0], n_t = wi.z > 0 ? ior[0] : ior[1];
            EXPECT_FLOAT_EQ(s.eta, refracted ? n_t / n_i : 1.0f);
            EXPECT_NEAR(s.pdf, b.Pdf(wi, s.wo), 2e-3f * s.pdf) << Describe(b);
            const Vec3 expected = b.Eval(wi, s.wo, Vec2()) * (std::fabs(s.wo.z) / s.pdf);
            ASSERT_NEAR(s.weight.x, expected.x, 2e-3f * std::max(1.0f, expected.x)) << Describe(b) << " " << theta;
          }
        }
      }
}

/// E[weight·eta²] over stratified samples: the reflected plus transmitted fraction of energy
/// (the radiance scaling of refraction undone), and the reflected part alone.
void Energy(const Bsdf& b, Vec3 wi, double* total, double* reflected) {
  const int n = 160;
  *total = *reflected = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      BsdfSample s;
      if (!b.Sample(wi, Vec2((i + 0.5f) / n, (j + 0.5f) / n), Vec2(), &s)) continue;
      const double e = double(s.weight.x) * s.eta * s.eta / (n * n);
      *total += e;
      if (s.wo.z * wi.z > 0) *reflected += e;
    }
}

/// The exact Fresnel reflectance at |cos θ| = c from the side of index n_i into n_t.
double RefFresnel(double c, double n_i, double n_t) {
  const double s = n_i / n_t * std::sqrt(std::max(0.0, 1 - c * c));
  if (s >= 1) return 1;
  const double t = std::sqrt(1 - s * s);
  const double rs = (n_i * c - n_t * t) / (n_i * c + n_t * t), rp = (n_t * c - n_i * t) / (n_t * c + n_i * t);
  return 0.5 * (rs * rs + rp * rp);
}

TEST(RoughDielectric, ReflectedPlusTransmittedIsAtMostOneAndNearlyOneWhenSmooth) {
  for (MicrofacetType t : kTypes)
    for (const auto& ior : kIors)
      for (double theta : {0.0, 45.0, 70.0, 135.0}) {
        const Vec3 wi = FromAngle(theta, 10);
        double smooth_total, smooth_reflected, total, reflected;
        Energy(RoughDielectric(t, 0.05f, ior[0], ior[1]), wi, &smooth_total, &smooth_reflected);
        EXPECT_LE(smooth_total, 1.0 + 1e-3);
        EXPECT_GT(smooth_total, 0.97) << ior[0] << "/" << ior[1] << " " << theta;
        // Nearly smooth (α = 0.01, blurring by well under a degree, so clear of the critical
        // angles here), the reflected share is the smooth interface's Fresnel reflectance.
        Energy(RoughDielectric(t, 0.01f, ior[0], ior[1]), wi, &smooth_total, &smooth_reflected);
        const double n_i = wi.z > 0 ? ior[1] : ior[0], n_t = wi.z > 0 ? ior[0] : ior[1];
        EXPECT_NEAR(smooth_reflected, RefFresnel(std::fabs(wi.z), n_i, n_t), 0.01) << ior[0] << " " << theta;
        EXPECT_NEAR(smooth_total, 1.0, 0.01);
        for (float a : {0.3f, 1.0f}) {
          Energy(RoughDielectric(t, a, ior[0], ior[1]), wi, &total, &reflected);
          EXPECT_LE(total, 1.0 + 1e-3) << a << " " << theta;
          EXPECT_GT(total, 0.3) << a << " " << theta;
        }
      }
}

TEST(RoughDielectric, ReciprocalUpToTheSquaredIndicesAcrossTheInterface) {
  // Radiance mode: f(wi, wo)/ηi² = f(wo, wi)/ηo², with ηi, ηo the indices on each direction's
  // side (the radiance scaling is not symmetric); reflection is plainly symmetric.
  for (MicrofacetType t : kTypes)
    for (const auto& ior : kIors) {
      const Bsdf b = RoughDielectric(t, 0.5f, ior[0], ior[1]);
      for (uint64_t k = 0; k < 400; ++k) {
        const Vec3 wi = RandomDirection(5, 2 * k), wo = RandomDirection(5, 2 * k + 1);
        const double n_i = wi.z > 0 ? ior[1] : ior[0], n_o = wo.z > 0 ? ior[1] : ior[0];
        const double f1 = b.Eval(wi, wo, Vec2()).x / (n_i * n_i), f2 = b.Eval(wo, wi, Vec2()).x / (n_o * n_o);
        ASSERT_NEAR(f1, f2, 2e-4 * std::max(1.0, f1)) << Describe(b) << " k " << k;
      }
    }
}

/// Mitsuba's microfacet model at m, written out here: D and the separable Smith G of GGX
/// (exact) and Beckmann (the rational approximation), isotropic.
double RefD(MicrofacetType t, double a, Vec3 m) {
  if (m.z <= 0) return 0;
  const double c2 = double(m.z) * m.z, tan2 = (1 - c2) / c2;
  if (t == MicrofacetType::kBeckmann) return std::exp(-tan2 / (a * a)) / (kPiD * a * a * c2 * c2);
  const double k = a * a + tan2;
  return a * a / (kPiD * c2 * c2 * k * k);
}
double RefG1(MicrofacetType t, double a, Vec3 v, Vec3 m) {
  if (double(Dot(v, m)) * v.z <= 0) return 0;
  const double c2 = double(v.z) * v.z, tan_t = std::sqrt(std::max(0.0, 1 - c2) / c2);
  if (tan_t == 0) return 1;
  if (t == MicrofacetType::kGgx) return 2 / (1 + std::sqrt(1 + a * a * tan_t * tan_t));
  const double b = 1 / (a * tan_t);
  if (b >= 1.6) return 1;
  return (3.535 * b + 2.181 * b * b) / (1 + 2.276 * b + 2.577 * b * b);
}

TEST(RoughDielectric, ValuesMatchWaltersModelAtFixedDirections) {
  for (MicrofacetType t : kTypes)
    for (const auto& ior : kIors)
      for (double a : {0.1, 0.5}) {
        const Bsdf b = RoughDielectric(t, float(a), ior[0], ior[1]);
        for (double ti : {20.0, 60.0, 150.0})
          for (double to : {30.0, 80.0, 110.0, 165.0}) {
            const Vec3 wi = FromAngle(ti, 0), wo = FromAngle(to, 200);
            const bool reflect = wi.z * wo.z > 0;
            const double n_i = wi.z > 0 ? ior[1] : ior[0], n_o = wo.z > 0 ? ior[1] : ior[0];
            // Generalised half vector −(n_i wi + n_o wo), turned up; reflection: wi + wo.
            Vec3 h = reflect ? wi + wo : wi * float(n_i) + wo * float(n_o);
            h = Normalize(h);
            if (h.z < 0) h = -h;
            const double wi_h = Dot(wi, h), wo_h = Dot(wo, h);
            const double f = RefFresnel(std::fabs(wi_h), wi_h > 0 ? ior[1] : ior[0], wi_h > 0 ? ior[0] : ior[1]);
            const double dg = RefD(t, a, h) * RefG1(t, a, wi, h) * RefG1(t, a, wo, h);
            const double ci = std::fabs(wi.z), co = std::fabs(wo.z);
            double ref;
            if (reflect) {
              ref = f * dg / (4 * ci * co);
            } else {
              // Walter's BTDF η_o²(1 − F)DG|wi·h||wo·h|/(ci co (η_i wi·h + η_o wo·h)²), times the
              // radiance scaling (η_i/η_o)².
              const double d = n_i * wi_h + n_o * wo_h;
              ref = n_i * n_i * (1 - f) * dg * std::fabs(wi_h * wo_h) / (ci * co * d * d);
            }
            const double got = b.Eval(wi, wo, Vec2()).x;
            EXPECT_NEAR(got, ref, 1e-4 * std::max(1.0, ref)) << Describe(b) << " " << ti << " " << to;
          }
      }
}

TEST(RoughPlastic, SamplingMatchesPdf) {
  // Every roughness at glass's index, every index at a middle roughness.
  std::vector<Bsdf> bsdfs;
  for (MicrofacetType t : kTypes) {
    for (float a : kAlphas) bsdfs.push_back(RoughPlastic(t, a, 1.5f, 1.0f, Vec3(0.6f, 0.3f, 0.2f)));
    for (const auto& ior : kIors)
      if (ior[0] != 1.5f) bsdfs.push_back(RoughPlastic(t, 0.3f, ior[0], ior[1], Vec3(0.6f, 0.3f, 0.2f)));
  }
  Bsdf all_normals = RoughPlastic(MicrofacetType::kBeckmann, 0.3f, 1.5f, 1.0f, Vec3(0.5f));
  all_normals.sample_visible = false;
  bsdfs.push_back(all_normals);
  ExpectSamplingMatchesPdf(bsdfs, {10.0, 50.0, 80.0}, 22);
}

TEST(RoughPlastic, WeightIsEvalCosOverPdfAndReciprocal) {
  for (bool nonlinear : {false, true}) {
    const Bsdf b = RoughPlastic(MicrofacetType::kGgx, 0.3f, 1.6f, 1.0f, Vec3(0.8f, 0.4f, 0.1f), nonlinear);
    for (uint64_t k = 0; k < 2000; ++k) {
      const Vec3 wi = RandomDirection(7, 2 * k), wo = RandomDirection(7, 2 * k + 1);
      const Vec3 f1 = b.Eval(wi, wo, Vec2()), f2 = b.Eval(wo, wi, Vec2());
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(f1[c], f2[c], 1e-5f * std::max(1.0f, f1[c]));
      if (wi.z <= 0 || wo.z <= 0) {
        EXPECT_EQ(f1, Vec3(0.0f));
        EXPECT_EQ(b.Pdf(wi, wo), 0.0f);
        continue;
      }
      Pcg32 rng = SampleRng(8, 0, k);
      const float u0 = rng.NextFloat();
      BsdfSample s;
      if (!b.Sample(wi, Vec2(u0, rng.NextFloat()), Vec2(), &s)) continue;
      EXPECT_FALSE(s.delta);
      EXPECT_EQ(s.eta, 1.0f);
      const Vec3 expected = b.Eval(wi, s.wo, Vec2()) * (s.wo.z / b.Pdf(wi, s.wo));
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(s.weight[c], expected[c], 1e-3f * std::max(1.0f, expected[c]));
    }
  }
}

/// The rough interface's transmittance (from outside, wi at cosine mu) or reflectance (from
/// inside, the interface seen with relative index 1/η) as the rough dielectric's sampling
/// weight integrates it: its mean weight·eta² over the lobe, by stratified samples. This
/// measures the same quantity as Mitsuba's quadrature through an independent path.
double InterfaceFraction(MicrofacetType t, float alpha, float eta, double mu, bool transmit, int n) {
  const Bsdf b = RoughDielectric(t, alpha, eta, 1.0f);
  const Vec3 wi(float(std::sqrt(1 - mu * mu)), 0.0f, float(transmit ? mu : -mu));
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      BsdfSample s;
      if (!b.Sample(wi, Vec2((i + 0.5f) / n, (j + 0.5f) / n), Vec2(), &s)) continue;
      const bool through = s.wo.z * wi.z < 0;
      if (through == transmit) sum += double(s.weight.x) * s.eta * s.eta;
    }
  return sum / (n * n);
}

TEST(RoughPlastic, CoatTermsMatchTheRoughInterfacesTransmissionAndReflection) {
  for (MicrofacetType t : kTypes)
    for (float a : {0.1f, 0.5f})
      for (float eta : {1.33f, 2.4f}) {
        const RoughPlasticTerms terms = ComputeRoughPlasticTerms(t, a, eta);
        for (int i : {8, 32, 63}) {
          const double mu = double(i) / 63;
          // Stratified sampling with the hashed lobe choice: within a few thousandths.
          EXPECT_NEAR(terms.external_transmittance[size_t(i)], InterfaceFraction(t, a, eta, mu, true, 200), 4e-3)
              << a << " " << eta << " mu " << mu;
        }
        EXPECT_NEAR(terms.ExternalTransmittance(0.5f),
                    0.5 * (terms.external_transmittance[31] + terms.external_transmittance[32]), 1e-6);
        // Internal reflectance: 2·mean(μ R_int(μ)) over the same 64 cosines.
        double sum = 0;
        for (int i = 0; i < RoughPlasticTerms::kResolution; ++i) {
          const double mu = std::max(1e-6, double(i) / 63);
          sum += mu * InterfaceFraction(t, a, eta, mu, false, 60);
        }
        // Mitsuba's Gauss–Legendre rule meets the jump at the critical angle (and for GGX the
        // kinks of the concentric sampling map), so its value is good to about 1%.
        EXPECT_NEAR(terms.internal_reflectance, 2 * sum / 64, 0.01) << a << " " << eta;
      }
}

TEST(RoughPlastic, ValuesMatchMitsubasModelAtFixedDirections) {
  const Vec3 rho(0.7f, 0.35f, 0.05f);
  for (MicrofacetType t : kTypes)
    for (bool nonlinear : {false, true}) {
      const double a = 0.3, int_ior = 1.5, ext_ior = 1.0, eta = int_ior / ext_ior;
      const Bsdf b = RoughPlastic(t, float(a), float(int_ior), float(ext_ior), rho, nonlinear);
      const RoughPlasticTerms& terms = *b.rough_plastic;
      for (double ti : {5.0, 40.0, 75.0})
        for (double to : {15.0, 55.0, 85.0}) {
          const Vec3 wi = FromAngle(ti, 0), wo = FromAngle(to, 160);
          const Vec3 h = Normalize(wi + wo);
          const double f = RefFresnel(Dot(wi, h), ext_ior, int_ior);
          const double glossy = f * RefD(t, a, h) * RefG1(t, a, wi, h) * RefG1(t, a, wo, h) / (4 * wi.z * wo.z);
          // The table interpolated by hand at both cosines.
          auto lerp = [&](double c) {
            const double x = c * 63;
            const int i = std::min(int(x), 62);
            return (1 - (x - i)) * terms.external_transmittance[size_t(i)] + (x - i) * terms.external_transmittance[size_t(i + 1)];
          };
          const double r = terms.internal_reflectance;
          for (int c = 0; c < 3; ++c) {
            const double base = rho[c] / (1 - (nonlinear ? rho[c] * r : r));
            const double ref = glossy + base * lerp(wi.z) * lerp(wo.z) / (kPiD * eta * eta);
            EXPECT_NEAR(b.Eval(wi, wo, Vec2())[c], ref, 1e-4 * std::max(1.0, ref)) << ti << " " << to;
          }
        }
    }
  const Bsdf b = RoughPlastic(MicrofacetType::kGgx, 0.2f, 1.5f, 1.0f, Vec3(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(b.Albedo(TexturePoint()), Vec3(0.1f, 0.2f, 0.3f));
  EXPECT_FALSE(b.IsDelta());
}

TEST(RoughPlastic, EnergyIsAtMostOne) {
  // A white base under the coat: at most all the light comes back, and nearly all when the
  // coat is nearly smooth; rougher coats lose what their single-scattering microfacet model
  // masks (Mitsuba's model has no multiple scattering between microfacets).
  for (MicrofacetType t : kTypes)
    for (float a : kAlphas)
      for (double theta : {0.0, 60.0, 85.0}) {
        const Bsdf b = RoughPlastic(t, a, 1.5f, 1.0f, Vec3(1.0f));
        double sum = 0;
        const int n = 120;
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            BsdfSample s;
            if (b.Sample(FromAngle(theta), Vec2((i + 0.5f) / n, (j + 0.5f) / n), Vec2(), &s)) sum += s.weight.x;
          }
        const double albedo = sum / (n * n);
        EXPECT_LE(albedo, 1.01) << a << " " << theta;
        EXPECT_GT(albedo, a < 0.1f && theta < 80 ? 0.95 : 0.1) << a << " " << theta;
      }
}

}  // namespace
}  // namespace lanes
