// Mitsuba's conductor and roughconductor (kConductor, kMitsubaRoughConductor): sampling
// against the pdf (χ²), the white furnace with F = 1, reciprocity, values against Mitsuba's
// formulas written out here (with the exact complex Fresnel equations), and the named
// materials against their spectra reduced independently.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "core/rng.h"
#include "harness/chi2.h"
#include "harness/sampling_chi2.h"
#include "harness/statistics.h"
#include "render/materials/bsdf.h"
#include "render/materials/conductor_presets.h"
#include "render/materials/texture.h"
#include "scene/spectrum_rgb.h"

namespace lanes {
namespace {

constexpr double kPiD = 3.14159265358979323846;

Bsdf Rough(MicrofacetType type, float alpha_u, float alpha_v, bool visible, Vec3 eta = Vec3(0.2f, 0.92f, 1.1f),
           Vec3 k = Vec3(3.9f, 2.45f, 2.14f)) {
  Bsdf b;
  b.type = BsdfType::kMitsubaRoughConductor;
  b.distribution = type;
  b.alpha_u = TextureParam(alpha_u);
  b.alpha_v = TextureParam(alpha_v);
  b.sample_visible = visible;
  b.conductor_eta = TextureParam(eta);
  b.conductor_k = TextureParam(k);
  return b;
}
/// Mitsuba's material "none": eta 0, k 1, F = 1 at every angle.
Bsdf White(MicrofacetType type, float alpha_u, float alpha_v, bool visible = true) {
  return Rough(type, alpha_u, alpha_v, visible, Vec3(0.0f), Vec3(1.0f));
}

std::string Describe(const Bsdf& b) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s alpha %g/%g visible %d", b.distribution == MicrofacetType::kGgx ? "ggx" : "beckmann",
                b.alpha_u.value.x, b.alpha_v.value.x, int(b.sample_visible));
  return buf;
}

Vec3 FromAngle(double theta_deg, double phi_deg = 0) {
  const double t = theta_deg * kPiD / 180, p = phi_deg * kPiD / 180;
  return Vec3(float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)), float(std::cos(t)));
}

/// The exact unpolarised Fresnel reflectance of a conductor by complex arithmetic (Born &
/// Wolf §14.2): Snell's law with a complex index, then the s and p amplitudes.
double ComplexFresnel(double cos_i, double eta, double k) {
  const std::complex<double> n(eta, k);
  const double sin2 = 1 - cos_i * cos_i;
  const std::complex<double> cos_t = std::sqrt(1.0 - sin2 / (n * n));
  const std::complex<double> rs = (cos_i - n * cos_t) / (cos_i + n * cos_t);
  const std::complex<double> rp = (n * cos_i - cos_t) / (n * cos_i + cos_t);
  return 0.5 * (std::norm(rs) + std::norm(rp));
}

TEST(MitsubaRoughConductor, SamplingMatchesPdf) {
  std::vector<Bsdf> bsdfs;
  for (MicrofacetType t : {MicrofacetType::kBeckmann, MicrofacetType::kGgx})
    for (bool visible : {true, false}) {
      for (float a : {0.05f, 0.2f, 0.5f, 1.0f}) bsdfs.push_back(Rough(t, a, a, visible));
      bsdfs.push_back(Rough(t, 0.05f, 0.3f, visible));
      bsdfs.push_back(Rough(t, 0.6f, 0.2f, visible));
    }
  const double angles[] = {10, 50, 80};
  SamplingChi2Options options;
  options.sample_count = 200000;
  options.seed = 41;
  options.level = SidakLevel(0.01, int(bsdfs.size() * std::size(angles)));
  int index = 0;
  for (const Bsdf& b : bsdfs)
    for (double theta : angles) {
      options.stream = uint64_t(index++);
      const Chi2Result r = Chi2TestBsdf(b, FromAngle(theta, 30), options);
      EXPECT_TRUE(r.passed) << Describe(b) << " at " << theta << " deg: " << r.Summary();
    }
}

TEST(MitsubaRoughConductor, WeightIsEvalCosOverPdf) {
  for (MicrofacetType t : {MicrofacetType::kBeckmann, MicrofacetType::kGgx})
    for (bool visible : {true, false})
      for (const Bsdf& b : {Rough(t, 0.3f, 0.3f, visible), Rough(t, 0.1f, 0.5f, visible)})
        for (double theta : {0.0, 40.0, 75.0}) {
          const Vec3 wi = FromAngle(theta, 15);
          for (uint64_t k = 0; k < 1000; ++k) {
            Pcg32 rng = SampleRng(8, uint64_t(theta), k);
            const float u0 = rng.NextFloat();
            BsdfSample s;
            if (!b.Sample(wi, Vec2(u0, rng.NextFloat()), Vec2(), &s)) continue;
            ASSERT_FALSE(s.delta);
            ASSERT_GT(s.wo.z, 0.0f);
            ASSERT_NEAR(s.pdf, b.Pdf(wi, s.wo), 2e-3f * s.pdf) << Describe(b);
            const Vec3 expected = b.Eval(wi, s.wo, Vec2()) * (s.wo.z / s.pdf);
            for (int c = 0; c < 3; ++c)
              ASSERT_NEAR(s.weight[c], expected[c], 3e-3f * std::max(1.0f, expected[c])) << Describe(b);
          }
        }
}

/// ∫ f(wi, wo) cos θo dωo: the directional albedo, by quadrature.
double Albedo(const Bsdf& b, Vec3 wi) {
  return AdaptiveSimpson2D(
      [&](double ct, double phi) { return double(b.Eval(wi, CosThetaPhiToDirection(ct, phi), Vec2()).x) * ct; }, 0, 0,
      1, 2 * kPiD, 1e-6, 14);
}

TEST(MitsubaRoughConductor, WhiteFurnaceLosesOnlyMaskedEnergy) {
  for (MicrofacetType t : {MicrofacetType::kBeckmann, MicrofacetType::kGgx}) {
    for (double theta : {0.0, 45.0, 70.0}) {
      // Smooth: almost nothing is masked.
      EXPECT_GT(Albedo(White(t, 0.05f, 0.05f), FromAngle(theta)), 0.985) << theta;
      for (const Bsdf& b : {White(t, 0.3f, 0.3f), White(t, 1.0f, 1.0f), White(t, 0.1f, 0.6f)})
        EXPECT_LE(Albedo(b, FromAngle(theta, 20)), 1.0 + 1e-3) << Describe(b) << " " << theta;
    }
    // Very rough and oblique: separable Smith masking-shadowing loses a visible fraction.
    EXPECT_LT(Albedo(White(t, 1.0f, 1.0f), FromAngle(70)), 0.9);
  }
  // The sampling weight (G1(wo) with visible normals) never exceeds 1, and its mean is the
  // quadrature's albedo.
  const Bsdf rough = White(MicrofacetType::kGgx, 0.8f, 0.8f);
  const Vec3 wi = FromAngle(65);
  RunningStats stats;
  for (uint64_t k = 0; k < 100000; ++k) {
    Pcg32 rng = SampleRng(12, 0, k);
    const float u0 = rng.NextFloat();
    BsdfSample s;
    const double w = rough.Sample(wi, Vec2(u0, rng.NextFloat()), Vec2(), &s) ? s.weight.x : 0.0;
    ASSERT_LE(w, 1.0 + 1e-6);
    stats.Add(w);
  }
  EXPECT_NEAR(stats.mean, Albedo(rough, wi), 4 * std::sqrt(stats.Variance() / 100000) + 1e-3);
}

TEST(MitsubaRoughConductor, Reciprocal) {
  for (MicrofacetType t : {MicrofacetType::kBeckmann, MicrofacetType::kGgx})
    for (const Bsdf& b : {Rough(t, 0.3f, 0.3f, true), Rough(t, 0.1f, 0.5f, false)})
      for (uint64_t k = 0; k < 500; ++k) {
        Pcg32 rng = SampleRng(3, 0, k);
        const Vec3 wi = FromAngle(85 * rng.NextFloat(), 360 * rng.NextFloat());
        const Vec3 wo = FromAngle(85 * rng.NextFloat(), 360 * rng.NextFloat());
        const Vec3 a = b.Eval(wi, wo, Vec2()), c = b.Eval(wo, wi, Vec2());
        for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(a[ch], c[ch], 1e-4f * std::max(1.0f, a[ch])) << Describe(b);
      }
}

TEST(MitsubaRoughConductor, ValuesMatchMitsubasFormulas) {
  // f = F(wi·h) D(h) G1(wi) G1(wo) / (4 cos θi cos θo), anisotropic GGX and Beckmann, with the
  // distribution's terms written out for this h.
  const double au = 0.25, av = 0.5;
  const Vec3 eta(0.2f, 0.92f, 1.1f), k(3.9f, 2.45f, 2.14f);
  const Vec3 spec(0.9f, 0.8f, 0.7f);
  const Vec3 wi = FromAngle(35, 20), wo = FromAngle(50, 170);
  const Vec3 h = Normalize(wi + wo);
  const double ct = h.z, tan2 = (1 - ct * ct) / (ct * ct);
  const double cos2_phi = h.x * h.x / (h.x * h.x + h.y * h.y), sin2_phi = 1 - cos2_phi;
  const double e = cos2_phi / (au * au) + sin2_phi / (av * av);
  auto projected_tan2 = [&](Vec3 v) { return (au * au * v.x * v.x + av * av * v.y * v.y) / (v.z * v.z); };
  for (MicrofacetType t : {MicrofacetType::kBeckmann, MicrofacetType::kGgx}) {
    double d, g1i, g1o;
    if (t == MicrofacetType::kGgx) {
      d = 1 / (kPiD * au * av * std::pow(ct, 4) * std::pow(1 + tan2 * e, 2));
      g1i = 2 / (1 + std::sqrt(1 + projected_tan2(wi)));
      g1o = 2 / (1 + std::sqrt(1 + projected_tan2(wo)));
    } else {
      d = std::exp(-tan2 * e) / (kPiD * au * av * std::pow(ct, 4));
      auto g1 = [&](Vec3 v) {
        const double a = 1 / std::sqrt(projected_tan2(v));
        return a >= 1.6 ? 1.0 : (3.535 * a + 2.181 * a * a) / (1 + 2.276 * a + 2.577 * a * a);
      };
      g1i = g1(wi);
      g1o = g1(wo);
    }
    Bsdf b = Rough(t, float(au), float(av), true, eta, k);
    b.specular_reflectance = TextureParam(spec);
    const Vec3 f = b.Eval(wi, wo, Vec2());
    for (int c = 0; c < 3; ++c) {
      const double expected =
          spec[c] * ComplexFresnel(Dot(wi, h), eta[c], k[c]) * d * g1i * g1o / (4 * wi.z * wo.z);
      EXPECT_NEAR(f[c], expected, 2e-4 * expected) << int(t) << " channel " << c;
    }
    // Pdf: visible normals D·G1(wi)/(4 cos θi); all normals D·cos θh/(4 wo·h).
    EXPECT_NEAR(b.Pdf(wi, wo), d * g1i / (4 * wi.z), 2e-4 * d * g1i / (4 * wi.z));
    b.sample_visible = false;
    EXPECT_NEAR(b.Pdf(wi, wo), d * ct / (4 * Dot(wo, h)), 2e-4 * d * ct / (4 * Dot(wo, h)));
  }
  // One-sided: nothing below the surface, either side.
  const Bsdf g = Rough(MicrofacetType::kGgx, 0.3f, 0.3f, true);
  EXPECT_EQ(g.Eval(FromAngle(120), wo, Vec2()), Vec3(0.0f));
  EXPECT_EQ(g.Eval(wi, FromAngle(100), Vec2()), Vec3(0.0f));
  EXPECT_EQ(g.Pdf(FromAngle(120), wo), 0.0f);
  BsdfSample s;
  EXPECT_FALSE(g.Sample(FromAngle(120), Vec2(0.3f, 0.3f), Vec2(), &s));
  EXPECT_FALSE(g.IsDelta());
  EXPECT_FALSE(g.Anisotropic());
  EXPECT_TRUE(Rough(MicrofacetType::kGgx, 0.1f, 0.3f, true).Anisotropic());
}

TEST(MitsubaConductor, SmoothConductorReflectsWithTheComplexFresnelTerm) {
  Bsdf b;
  b.type = BsdfType::kConductor;
  b.conductor_eta = TextureParam(Vec3(0.2f, 0.92f, 1.1f));
  b.conductor_k = TextureParam(Vec3(3.9f, 2.45f, 2.14f));
  b.specular_reflectance = TextureParam(Vec3(0.5f, 1.0f, 0.8f));
  EXPECT_TRUE(b.IsDelta());
  for (double theta : {0.0, 30.0, 60.0, 85.0}) {
    const Vec3 wi = FromAngle(theta, 40);
    BsdfSample s;
    ASSERT_TRUE(b.Sample(wi, Vec2(0.1f, 0.9f), Vec2(), &s));
    EXPECT_TRUE(s.delta);
    EXPECT_NEAR(Length(s.wo - Vec3(-wi.x, -wi.y, wi.z)), 0.0f, 1e-6f);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(s.weight[c], b.specular_reflectance.value[c] * ComplexFresnel(wi.z, b.conductor_eta.value[c],
                                                                                 b.conductor_k.value[c]),
                  1e-5);
    EXPECT_EQ(b.Eval(wi, s.wo, Vec2()), Vec3(0.0f));
    EXPECT_EQ(b.Pdf(wi, s.wo), 0.0f);
  }
  BsdfSample s;
  EXPECT_FALSE(b.Sample(FromAngle(100), Vec2(0.5f, 0.5f), Vec2(), &s));
  // Albedo: the normal-incidence reflectance times specular_reflectance.
  const Vec3 a = b.Albedo(Vec2());
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(a[c], b.specular_reflectance.value[c] * ComplexFresnel(1, b.conductor_eta.value[c], b.conductor_k.value[c]),
                1e-5);
  // Every sample is the mirror direction (the harness's discrete test).
  SamplingChi2Options options;
  options.sample_count = 20000;
  EXPECT_TRUE(Chi2TestBsdf(b, FromAngle(30), options).passed);
}

TEST(MitsubaRoughConductor, TexturedParametersAreLookedUpAtThePoint) {
  // A 1 x 1 texture of grey 0.6 for alpha, and a per-channel eta texture: the BSDF at any
  // point equals the one with those constants (roughness as a float: the texture's luminance).
  auto solid = [](Vec3 c) {
    RgbImage image;
    image.width = image.height = 1;
    image.rgb = {c.x, c.y, c.z};
    return std::make_shared<const Texture>(image);
  };
  Bsdf textured = Rough(MicrofacetType::kGgx, 0.1f, 0.1f, true);
  textured.alpha_u.texture = textured.alpha_v.texture = solid(Vec3(0.6f));
  textured.conductor_eta.texture = solid(Vec3(0.3f, 0.5f, 0.7f));
  textured.specular_reflectance.texture = solid(Vec3(0.5f));
  Bsdf constant = Rough(MicrofacetType::kGgx, 0.6f, 0.6f, true, Vec3(0.3f, 0.5f, 0.7f));
  constant.specular_reflectance = TextureParam(Vec3(0.5f));
  EXPECT_FALSE(textured.Anisotropic());  // the same texture for both
  const Vec3 wi = FromAngle(40, 10), wo = FromAngle(30, 200);
  const TexturePoint at(Vec2(0.3f, 0.7f));
  const Vec3 a = textured.Eval(wi, wo, at), b = constant.Eval(wi, wo, at);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-4f * b[c]);
  EXPECT_NEAR(textured.Pdf(wi, wo, at), constant.Pdf(wi, wo, at), 1e-4f * constant.Pdf(wi, wo, at));
  const Vec3 albedo = textured.Albedo(at), expected = constant.Albedo(at);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(albedo[c], expected[c], 1e-5f);
}

// Mitsuba's data/ior/Au.{eta,k}.spd (luxpop data), for reducing gold independently of the
// generator.
constexpr double kAuWavelengths[] = {
    298.757050, 302.400421, 306.133759, 309.960449, 313.884003, 317.908142, 322.036835, 326.274139, 330.624481,
    335.092377, 339.682678, 344.400482, 349.251221, 354.240509, 359.374420, 364.659332, 370.102020, 375.709625,
    381.489777, 387.450562, 393.600555, 399.948975, 406.505493, 413.280579, 420.285339, 427.531647, 435.032196,
    442.800629, 450.851562, 459.200653, 467.864838, 476.862213, 486.212463, 495.936707, 506.057861, 516.600769,
    527.592224, 539.061646, 551.040771, 563.564453, 576.670593, 590.400818, 604.800842, 619.920898, 635.816284,
    652.548279, 670.184753, 688.800964, 708.481018, 729.318665, 751.419250, 774.901123, 799.897949, 826.561157,
    855.063293, 885.601257};
constexpr double kAuEta[] = {
    1.795000, 1.812000, 1.822625, 1.830000, 1.837125, 1.840000, 1.834250, 1.824000, 1.812000, 1.798000, 1.782000,
    1.766000, 1.752500, 1.740000, 1.727625, 1.716000, 1.705875, 1.696000, 1.684750, 1.674000, 1.666000, 1.658000,
    1.647250, 1.636000, 1.628000, 1.616000, 1.596250, 1.562000, 1.502125, 1.426000, 1.345875, 1.242000, 1.086750,
    0.916000, 0.754500, 0.608000, 0.491750, 0.402000, 0.345500, 0.306000, 0.267625, 0.236000, 0.212375, 0.194000,
    0.177750, 0.166000, 0.161000, 0.160000, 0.160875, 0.164000, 0.169500, 0.176000, 0.181375, 0.188000, 0.198125,
    0.210000};
constexpr double kAuK[] = {
    1.920375, 1.920000, 1.918875, 1.916000, 1.911375, 1.904000, 1.891375, 1.878000, 1.868250, 1.860000, 1.851750,
    1.846000, 1.845250, 1.848000, 1.852375, 1.862000, 1.883000, 1.906000, 1.922500, 1.936000, 1.947750, 1.956000,
    1.959375, 1.958000, 1.951375, 1.940000, 1.924500, 1.904000, 1.875875, 1.846000, 1.814625, 1.796000, 1.797375,
    1.840000, 1.956500, 2.120000, 2.326250, 2.540000, 2.730625, 2.880000, 2.940625, 2.970000, 3.015000, 3.060000,
    3.070000, 3.150000, 3.445812, 3.800000, 4.087687, 4.357000, 4.610188, 4.860000, 5.125813, 5.390000, 5.631250,
    5.880000};

Vec3 Reduce(const double* values) {
  std::vector<SpectrumSample> s;
  for (size_t i = 0; i < std::size(kAuWavelengths); ++i) s.push_back({kAuWavelengths[i], values[i]});
  return SpectrumToLinearSrgb(s);
}

TEST(ConductorPresets, GoldMatchesItsSpectraReducedIndependently) {
  const ConductorPreset* au = FindConductorPreset("Au");
  ASSERT_NE(au, nullptr);
  const Vec3 eta = Reduce(kAuEta), k = Reduce(kAuK);
  for (int c = 0; c < 3; ++c) {
    // The generator integrates against the CIE tables as Mitsuba does; SpectrumToLinearSrgb
    // against Wyman et al.'s fit of them, which is within about 1% here.
    EXPECT_NEAR(au->eta[c], eta[c], 0.015 * std::max(1.0f, eta[c])) << c;
    EXPECT_NEAR(au->k[c], k[c], 0.015 * std::max(1.0f, k[c])) << c;
  }
}

TEST(ConductorPresets, NormalIncidenceReflectanceLooksLikeTheMetal) {
  auto f0 = [](const char* name) {
    const ConductorPreset* p = FindConductorPreset(name);
    EXPECT_NE(p, nullptr) << name;
    Vec3 r;
    for (int c = 0; c < 3; ++c) r[c] = float(ComplexFresnel(1, p->eta[c], p->k[c]));
    return r;
  };
  // Published normal-incidence reflectances (linear sRGB; Hoffman, "Physics and Math of
  // Shading", SIGGRAPH 2015 course: silver 0.95 0.93 0.88, aluminium 0.91 0.92 0.92, gold
  // 1.00 0.71 0.29, copper 0.95 0.64 0.54). Reducing eta and k to RGB before the Fresnel term,
  // as Mitsuba's RGB modes do, shifts the coloured metals by up to about 0.1.
  const Vec3 ag = f0("Ag"), al = f0("Al"), au = f0("Au"), cu = f0("Cu");
  const Vec3 published[] = {{0.95f, 0.93f, 0.88f}, {0.91f, 0.92f, 0.92f}, {1.00f, 0.71f, 0.29f}, {0.95f, 0.64f, 0.54f}};
  const Vec3 ours[] = {ag, al, au, cu};
  for (int m = 0; m < 4; ++m)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(ours[m][c], published[m][c], 0.12) << m << " " << c;
  EXPECT_GT(au.x, au.y);
  EXPECT_GT(au.y, au.z);
  EXPECT_GT(cu.x, cu.y);
  EXPECT_EQ(FindConductorPreset("none"), nullptr);
  EXPECT_EQ(FindConductorPreset("au"), nullptr);  // names are case-sensitive file names
}

}  // namespace
}  // namespace lanes
