// Mitsuba 3's composite BSDFs (blendbsdf, mask, null, twosided with two sides, normalmap,
// bumpmap): sampling against the pdf (χ²), reciprocity of the non-delta lobes, the limits
// that must equal a nested BSDF exactly, and values against Mitsuba's formulas at fixed
// directions, computed here independently of the lobe code.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "core/rng.h"
#include "core/warp.h"
#include "harness/chi2.h"
#include "harness/sampling_chi2.h"
#include "harness/statistics.h"
#include "render/materials/bsdf.h"
#include "render/materials/texture.h"

namespace lanes {
namespace {

constexpr double kPiD = 3.14159265358979323846;

std::shared_ptr<const Bsdf> Diffuse(Vec3 albedo) {
  Bsdf b;
  b.type = BsdfType::kDiffuse;
  b.albedo = albedo;
  return std::make_shared<const Bsdf>(b);
}
std::shared_ptr<const Bsdf> Conductor(float alpha) {
  Bsdf b;
  b.type = BsdfType::kRoughConductor;
  b.alpha = alpha;
  return std::make_shared<const Bsdf>(b);
}
std::shared_ptr<const Bsdf> Mirror() {
  Bsdf b;
  b.type = BsdfType::kMirror;
  return std::make_shared<const Bsdf>(b);
}
Bsdf Blend(std::shared_ptr<const Bsdf> a, std::shared_ptr<const Bsdf> b, float weight) {
  Bsdf c;
  c.type = BsdfType::kBlend;
  c.nested[0] = std::move(a);
  c.nested[1] = std::move(b);
  c.weight = TextureParam(weight);
  return c;
}
Bsdf Mask(std::shared_ptr<const Bsdf> a, float opacity) {
  Bsdf c;
  c.type = BsdfType::kMask;
  c.nested[0] = std::move(a);
  c.weight = TextureParam(opacity);
  return c;
}
Bsdf Perturbing(BsdfType type, std::shared_ptr<const Bsdf> a, TextureParam map) {
  Bsdf c;
  c.type = type;
  c.nested[0] = std::move(a);
  c.map = std::move(map);
  return c;
}

Vec3 FromAngle(double theta_deg, double phi_deg = 0) {
  const double t = theta_deg * kPiD / 180, p = phi_deg * kPiD / 180;
  return Vec3(float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)), float(std::cos(t)));
}

bool SameBits(const BsdfSample& a, const BsdfSample& b) {
  return std::memcmp(&a.wo, &b.wo, sizeof a.wo) == 0 && std::memcmp(&a.weight, &b.weight, sizeof a.weight) == 0 &&
         std::memcmp(&a.pdf, &b.pdf, sizeof a.pdf) == 0 && a.delta == b.delta && a.eta == b.eta;
}
bool SameBits(Vec3 a, Vec3 b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(CompositeChi2, BlendSamplingMatchesPdf) {
  const Bsdf blends[] = {Blend(Diffuse(Vec3(0.5f)), Conductor(0.2f), 0.3f),
                         Blend(Conductor(0.05f), Conductor(0.6f), 0.7f)};
  const double angles[] = {10, 60, 85};
  SamplingChi2Options options;
  options.sample_count = 300000;
  options.seed = 21;
  options.level = SidakLevel(0.01, int(std::size(blends) * std::size(angles)));
  int index = 0;
  for (const Bsdf& b : blends)
    for (double theta : angles) {
      options.stream = uint64_t(index++);
      const Chi2Result r = Chi2TestBsdf(b, FromAngle(theta, 40), options);
      EXPECT_TRUE(r.passed) << "blend " << index << " at " << theta << " deg: " << r.Summary();
    }
}

TEST(CompositeChi2, TwoSidedSamplesEachSideAgainstItsPdf) {
  Bsdf two;
  two.type = BsdfType::kTwoSided;
  two.nested[0] = Conductor(0.1f);
  two.nested[1] = std::make_shared<const Bsdf>(Blend(Diffuse(Vec3(0.4f)), Conductor(0.4f), 0.5f));
  SamplingChi2Options options;
  options.sample_count = 300000;
  options.seed = 22;
  options.level = SidakLevel(0.01, 2);
  for (const double theta : {45.0, 135.0}) {
    options.stream = uint64_t(theta);
    const Chi2Result r = Chi2TestBsdf(two, FromAngle(theta, 70), options);
    EXPECT_TRUE(r.passed) << "twosided at " << theta << " deg: " << r.Summary();
  }
}

TEST(CompositeChi2, MaskSamplingMatchesPdfAndPassesThroughAtOneMinusOpacity) {
  // The mask's non-delta samples must be distributed as its Pdf (opacity · nested pdf) over
  // all samples drawn; the rest pass straight through, at the rate 1 − opacity.
  const float opacity = 0.35f;
  const Bsdf masks[] = {Mask(Diffuse(Vec3(0.5f)), opacity), Mask(Conductor(0.3f), opacity)};
  for (size_t m = 0; m < std::size(masks); ++m) {
    const Bsdf& b = masks[m];
    const Vec3 wi = FromAngle(50, 20);
    const int res = 10;
    const uint64_t n = 300000;
    Chi2Table table(res, 2 * res, -1, 1, 0, 2 * kPiD);
    uint64_t through = 0;
    for (uint64_t k = 0; k < n; ++k) {
      Pcg32 rng = SampleRng(31, m, k);
      const float u0 = rng.NextFloat();
      BsdfSample s;
      if (!b.Sample(wi, Vec2(u0, rng.NextFloat()), Vec2(), &s)) continue;
      if (s.delta) {
        ASSERT_EQ(s.wo, -wi);
        ASSERT_EQ(s.weight, Vec3(1.0f));
        ASSERT_EQ(s.pdf, 1.0f - opacity);
        ++through;
        continue;
      }
      const Vec2 c = DirectionToCosThetaPhi(s.wo);
      table.Add(c.x, c.y);
    }
    table.IntegrateExpected([&](double ct, double phi) { return double(b.Pdf(wi, CosThetaPhiToDirection(ct, phi))); },
                            double(n));
    const Chi2Result r = table.Test(double(n), 5, SidakLevel(0.01, int(std::size(masks))));
    EXPECT_TRUE(r.passed) << "mask " << m << ": " << r.Summary();
    const double rate = double(through) / double(n), sd = std::sqrt(opacity * (1.0 - opacity) / double(n));
    EXPECT_NEAR(rate, 1.0 - opacity, 5 * sd);
  }
}

TEST(CompositeEval, ReciprocalWhereNotDelta) {
  const Bsdf composites[] = {Blend(Diffuse(Vec3(0.5f)), Conductor(0.2f), 0.3f), Mask(Conductor(0.4f), 0.6f)};
  for (const Bsdf& b : composites)
    for (uint64_t k = 0; k < 500; ++k) {
      Pcg32 rng = SampleRng(12, 0, k);
      const float a = rng.NextFloat(), c = rng.NextFloat(), d = rng.NextFloat(), e = rng.NextFloat();
      const Vec3 wi = SquareToUniformSphere(Vec2(a, c)), wo = SquareToUniformSphere(Vec2(d, e));
      const Vec3 f1 = b.Eval(wi, wo, Vec2()), f2 = b.Eval(wo, wi, Vec2());
      for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(f1[ch], f2[ch], 1e-4f * std::max(1.0f, f1[ch]));
    }
}

TEST(CompositeEval, BlendWeightZeroAndOneAreTheNestedBsdf) {
  const auto d = Diffuse(Vec3(0.2f, 0.5f, 0.7f));
  const auto c = Conductor(0.25f);
  const Bsdf at0 = Blend(d, c, 0.0f), at1 = Blend(c, d, 1.0f);
  for (uint64_t k = 0; k < 2000; ++k) {
    Pcg32 rng = SampleRng(13, 0, k);
    const float a = rng.NextFloat(), e = rng.NextFloat(), f = rng.NextFloat(), g = rng.NextFloat();
    const Vec3 wi = SquareToCosineHemisphere(Vec2(a, e)), wo = SquareToUniformSphere(Vec2(f, g));
    for (const Bsdf* blend : {&at0, &at1}) {
      ASSERT_TRUE(SameBits(blend->Eval(wi, wo, Vec2()), d->Eval(wi, wo, Vec2())));
      ASSERT_EQ(blend->Pdf(wi, wo), d->Pdf(wi, wo));
      BsdfSample want, got;
      const Vec2 u(rng.NextFloat(), rng.NextFloat());
      ASSERT_EQ(blend->Sample(wi, u, Vec2(), &got), d->Sample(wi, u, Vec2(), &want));
      ASSERT_TRUE(SameBits(got, want));
    }
  }
}

TEST(CompositeEval, ValuesMatchMitsubasFormulas) {
  const Vec3 wi = FromAngle(30, 10), wo = FromAngle(55, 200);
  const Vec3 a0(0.2f, 0.4f, 0.6f), a1(0.9f, 0.1f, 0.3f);
  // blendbsdf: (1 − w)·f0 + w·f1, pdf likewise; Lambertian f = ρ/π, pdf = cos θo/π.
  const Bsdf blend = Blend(Diffuse(a0), Diffuse(a1), 0.25f);
  const Vec3 f = blend.Eval(wi, wo, Vec2());
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], (0.75 * a0[c] + 0.25 * a1[c]) / kPiD, 1e-7);
  EXPECT_NEAR(blend.Pdf(wi, wo), wo.z / kPiD, 1e-7);
  // mask: opacity·f, opacity·pdf.
  const Bsdf mask = Mask(Diffuse(a0), 0.4f);
  EXPECT_NEAR(mask.Eval(wi, wo, Vec2()).y, 0.4 * a0.y / kPiD, 1e-7);
  EXPECT_NEAR(mask.Pdf(wi, wo), 0.4 * wo.z / kPiD, 1e-7);
  // A weight given as a texture is read as its luminance, clamped to [0, 1].
  RgbImage grey{1, 1, {2.0f, 2.0f, 2.0f}};
  Bsdf clamped = Blend(Diffuse(a0), Diffuse(a1), 0.0f);
  clamped.weight.texture = std::make_shared<const Texture>(grey);
  EXPECT_NEAR(clamped.Eval(wi, wo, Vec2()).x, a1.x / kPiD, 1e-7);
  // null: nothing but the pass-through, pdf 1.
  Bsdf null;
  null.type = BsdfType::kNull;
  EXPECT_TRUE(null.IsDelta());
  EXPECT_EQ(null.Eval(wi, wo, Vec2()), Vec3(0.0f));
  EXPECT_EQ(null.Pdf(wi, wo), 0.0f);
  BsdfSample s;
  ASSERT_TRUE(null.Sample(wi, Vec2(0.3f, 0.8f), Vec2(), &s));
  EXPECT_EQ(s.wo, -wi);
  EXPECT_EQ(s.weight, Vec3(1.0f));
  EXPECT_EQ(s.pdf, 1.0f);
  EXPECT_TRUE(s.delta);
  // twosided with two BSDFs: the front one above, the back one (mirrored) below.
  Bsdf two;
  two.type = BsdfType::kTwoSided;
  two.nested[0] = Diffuse(a0);
  two.nested[1] = Diffuse(a1);
  const Vec3 below_i(wi.x, wi.y, -wi.z), below_o(wo.x, wo.y, -wo.z);
  EXPECT_NEAR(two.Eval(wi, wo, Vec2()).x, a0.x / kPiD, 1e-7);
  EXPECT_NEAR(two.Eval(below_i, below_o, Vec2()).x, a1.x / kPiD, 1e-7);
  EXPECT_EQ(two.Eval(below_i, wo, Vec2()), Vec3(0.0f));
  EXPECT_NEAR(two.Pdf(below_i, below_o), -below_o.z / kPiD, 1e-7);
  ASSERT_TRUE(two.Sample(below_i, Vec2(0.3f, 0.6f), Vec2(), &s));
  EXPECT_LT(s.wo.z, 0.0f);
  EXPECT_EQ(s.weight, a1);
  // Delta-ness and the lobe kinds composites report.
  EXPECT_FALSE(blend.IsDelta());
  EXPECT_TRUE(Blend(Mirror(), Mirror(), 0.5f).IsDelta());
  EXPECT_TRUE(Mask(Mirror(), 0.5f).IsDelta());
  EXPECT_TRUE(mask.HasDeltaLobe());
  EXPECT_FALSE(blend.HasDeltaLobe());
  EXPECT_TRUE(mask.HasTransmission());
  EXPECT_FALSE(blend.NeedsTangentFrame());
}

TEST(PerturbedFrame, FlatNormalMapAndConstantBumpAreTheNestedBsdf) {
  const auto d = Diffuse(Vec3(0.3f, 0.6f, 0.9f));
  const Bsdf flat = Perturbing(BsdfType::kNormalMap, d, TextureParam(Vec3(0.5f, 0.5f, 1.0f)));
  const Bsdf bump = Perturbing(BsdfType::kBumpMap, d, TextureParam(0.7f));
  EXPECT_TRUE(flat.NeedsTangentFrame());
  EXPECT_TRUE(Blend(d, std::make_shared<const Bsdf>(bump), 0.5f).NeedsTangentFrame());
  for (uint64_t k = 0; k < 2000; ++k) {
    Pcg32 rng = SampleRng(14, 0, k);
    const float a = rng.NextFloat(), e = rng.NextFloat(), f = rng.NextFloat(), g = rng.NextFloat();
    const Vec3 wi = SquareToCosineHemisphere(Vec2(a, e)), wo = SquareToUniformSphere(Vec2(f, g));
    const Vec2 u(rng.NextFloat(), rng.NextFloat());
    // (0.5, 0.5, 1) is exactly +z, and the world frame stands for the surface: bit for bit.
    ASSERT_TRUE(SameBits(flat.Eval(wi, wo, Vec2()), d->Eval(wi, wo, Vec2())));
    ASSERT_EQ(flat.Pdf(wi, wo), d->Pdf(wi, wo));
    BsdfSample want, got;
    ASSERT_EQ(flat.Sample(wi, u, Vec2(), &got), d->Sample(wi, u, Vec2(), &want));
    ASSERT_TRUE(SameBits(got, want));
    // A constant height has no gradient: the bumped normal is the shading normal again.
    const Vec3 fb = bump.Eval(wi, wo, Vec2()), fd = d->Eval(wi, wo, Vec2());
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(fb[c], fd[c], 1e-6f);
  }
}

TEST(PerturbedFrame, TiltedNormalMapMatchesTheAnalyticFrame) {
  // A constant map tilting the normal by 30 degrees towards +x: n' = (sin 30, 0, cos 30).
  const double tilt = 30 * kPiD / 180;
  const Vec3 rgb(float(0.5 + 0.5 * std::sin(tilt)), 0.5f, float(0.5 + 0.5 * std::cos(tilt)));
  const Vec3 albedo(0.8f);
  const Bsdf b = Perturbing(BsdfType::kNormalMap, Diffuse(albedo), TextureParam(rgb));
  const Vec3 n(float(std::sin(tilt)), 0.0f, float(std::cos(tilt)));
  for (uint64_t k = 0; k < 4000; ++k) {
    Pcg32 rng = SampleRng(15, 0, k);
    const float a = rng.NextFloat(), e = rng.NextFloat(), f = rng.NextFloat(), g = rng.NextFloat();
    const Vec3 wi = SquareToUniformSphere(Vec2(a, e)), wo = SquareToUniformSphere(Vec2(f, g));
    // Mitsuba: the nested diffuse in the tilted frame, times cos θ'o (in its eval), where wi
    // and wo are above the tilted surface and wo on the same side of both frames; lanes'
    // Eval leaves the unperturbed cos θo to the integrator.
    const bool lit = Dot(wi, n) > 0 && Dot(wo, n) > 0 && wo.z > 0;
    const double want = lit ? albedo.x / kPiD * Dot(wo, n) / wo.z : 0.0;
    ASSERT_NEAR(b.Eval(wi, wo, Vec2()).x * (lit ? wo.z : 1.0f), lit ? want * wo.z : 0.0, 2e-6);
    const double pdf = lit ? Dot(wo, n) / kPiD : 0.0;
    ASSERT_NEAR(b.Pdf(wi, wo), pdf, 2e-6);
  }
  // Samples: cosine-distributed about n', weight the albedo, never below either surface.
  const Vec3 wi = FromAngle(20, 0);
  double mean_cos = 0;
  int kept = 0;
  for (uint64_t k = 0; k < 20000; ++k) {
    Pcg32 rng = SampleRng(16, 0, k);
    const float u0 = rng.NextFloat();
    BsdfSample s;
    if (!b.Sample(wi, Vec2(u0, rng.NextFloat()), Vec2(), &s)) continue;
    ASSERT_GT(s.wo.z, 0.0f);
    ASSERT_GT(Dot(s.wo, n), -1e-6f);
    ASSERT_EQ(s.weight, albedo);
    mean_cos += Dot(s.wo, n);
    ++kept;
  }
  // Cosine-weighted about n', less what falls below the unperturbed surface: the kept
  // fraction and E[cos θ' | kept], integrated over n'-hemisphere directions with z > 0.
  const Frame about(n);
  double fraction = 0, cos_moment = 0;
  const int nt = 400, np = 800;
  for (int i = 0; i < nt; ++i)
    for (int j = 0; j < np; ++j) {
      const double t = (i + 0.5) * (kPiD / 2) / nt, p = (j + 0.5) * (2 * kPiD) / np;
      const Vec3 w = about.ToWorld(Vec3(float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)), float(std::cos(t))));
      if (!(w.z > 0)) continue;
      const double dm = std::cos(t) * std::sin(t) / kPiD * (kPiD / 2 / nt) * (2 * kPiD / np);
      fraction += dm;
      cos_moment += std::cos(t) * dm;
    }
  const double n_samples = 20000;
  EXPECT_NEAR(kept / n_samples, fraction, 5 * std::sqrt(fraction * (1 - fraction) / n_samples) + 1e-3);
  EXPECT_NEAR(mean_cos / kept, cos_moment / fraction, 0.01);
}

TEST(PerturbedFrame, BumpRampTiltsTheNormalAgainstTheGradient) {
  // Height h(u, v) = u along a 2x1 texture (0 then 1, bilinear): with dp/du = x, dp/dv = y and
  // ns = ng = z, the displaced surface's partials are (1, 0, s·dh/du) and (0, 1, 0), whose
  // cross product is (−s·dh/du, 0, 1) normalised.
  RgbImage ramp{2, 1, {0.0f, 0.0f, 0.0f, 1.0f, 1.0f, 1.0f}};
  TextureParam height;
  height.texture = std::make_shared<const Texture>(ramp);
  Bsdf b = Perturbing(BsdfType::kBumpMap, Diffuse(Vec3(0.5f)), height);
  b.bump_scale = 0.25f;
  const TexturePoint at(Vec2(0.5f, 0.5f));
  // Between the two texel centres (u = 0.25 and 0.75) h rises by 1 over 0.5 of u.
  const float slope = 0.25f * 2.0f;
  const Vec3 n = Normalize(Vec3(-slope, 0.0f, 1.0f));
  for (double theta : {-80.0, -40.0, 0.0, 40.0, 80.0}) {
    const Vec3 wo = FromAngle(std::fabs(theta), theta < 0 ? 180 : 0);
    const Vec3 wi(0, 0, 1);
    const double want = Dot(wo, n) > 0 ? 0.5 / kPiD * Dot(wo, n) / wo.z : 0.0;
    EXPECT_NEAR(b.Eval(wi, wo, at).x, want, 1e-4) << theta;
  }
}

}  // namespace
}  // namespace lanes
