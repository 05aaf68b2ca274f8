// Bsdf's batched calls (the wavefront's shading stage) against its per-direction calls: every
// element must be bit-identical, for every type, twosided or not, textured or not, with
// directions on both sides of the surface and sample numbers across [0, 1).
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

#include "core/rng.h"
#include "core/warp.h"
#include "render/materials/bsdf.h"
#include "render/materials/rough_plastic_terms.h"
#include "render/materials/texture.h"

namespace lanes {
namespace {

bool SameBits(Vec3 a, Vec3 b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool SameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::vector<Bsdf> EveryKind() {
  std::vector<Bsdf> out;
  Bsdf diffuse;
  diffuse.albedo = Vec3(0.7f, 0.5f, 0.3f);
  out.push_back(diffuse);
  RgbImage image;
  image.width = 2;
  image.height = 2;
  image.rgb = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0.5f, 0.5f, 0.5f};
  Bsdf textured = diffuse;
  textured.albedo.texture = std::make_shared<const Texture>(image);
  out.push_back(textured);
  Bsdf mirror;
  mirror.type = BsdfType::kMirror;
  out.push_back(mirror);
  Bsdf glass;
  glass.type = BsdfType::kDielectric;
  out.push_back(glass);
  Bsdf microfacet;
  microfacet.type = BsdfType::kMicrofacet;
  microfacet.alpha = 0.3f;
  microfacet.kd = Vec3(0.2f, 0.3f, 0.4f);
  out.push_back(microfacet);
  Bsdf conductor;
  conductor.type = BsdfType::kRoughConductor;
  conductor.alpha = 0.2f;
  out.push_back(conductor);
  Bsdf smooth_metal;  // Mitsuba's conductor, gold-like, with a textured specular_reflectance
  smooth_metal.type = BsdfType::kConductor;
  smooth_metal.conductor_eta = TextureParam(Vec3(0.14f, 0.37f, 1.44f));
  smooth_metal.conductor_k = TextureParam(Vec3(3.98f, 2.38f, 1.6f));
  smooth_metal.specular_reflectance.texture = std::make_shared<const Texture>(image);
  out.push_back(smooth_metal);
  for (MicrofacetType t : {MicrofacetType::kBeckmann, MicrofacetType::kGgx}) {
    Bsdf rough = smooth_metal;  // Mitsuba's roughconductor, anisotropic, textured alpha_v
    rough.type = BsdfType::kMitsubaRoughConductor;
    rough.distribution = t;
    rough.alpha_u = TextureParam(0.15f);
    rough.alpha_v.texture = std::make_shared<const Texture>(image);
    rough.sample_visible = t == MicrofacetType::kGgx;
    out.push_back(rough);
  }
  // Mitsuba's dielectric family and plastics.
  Bsdf thin;
  thin.type = BsdfType::kThinDielectric;
  out.push_back(thin);
  Bsdf plastic;
  plastic.type = BsdfType::kPlastic;
  plastic.diffuse_reflectance.texture = std::make_shared<const Texture>(image);
  out.push_back(plastic);
  Bsdf rough_glass;
  rough_glass.type = BsdfType::kRoughDielectric;
  rough_glass.alpha_u = rough_glass.alpha_v = TextureParam(0.3f);
  out.push_back(rough_glass);
  Bsdf rough_plastic;
  rough_plastic.type = BsdfType::kRoughPlastic;
  rough_plastic.alpha_u = rough_plastic.alpha_v = TextureParam(0.2f);
  rough_plastic.diffuse_reflectance = TextureParam(Vec3(0.3f, 0.6f, 0.2f));
  PrepareRoughPlastic(&rough_plastic);
  out.push_back(rough_plastic);
  // Composites, which the batch hands to the per-direction calls.
  Bsdf blend;
  blend.type = BsdfType::kBlend;
  blend.weight = TextureParam(0.3f);
  blend.nested[0] = std::make_shared<const Bsdf>(diffuse);
  blend.nested[1] = std::make_shared<const Bsdf>(conductor);
  out.push_back(blend);
  Bsdf mask;
  mask.type = BsdfType::kMask;
  mask.weight = TextureParam(0.6f);
  mask.nested[0] = std::make_shared<const Bsdf>(plastic);
  out.push_back(mask);
  const size_t one_sided = out.size();
  for (size_t i = 0; i < one_sided; ++i) {
    if (out[i].HasTransmission()) continue;
    Bsdf two = out[i];
    two.two_sided = true;
    out.push_back(two);
  }
  return out;
}

TEST(BsdfBatch, EveryElementEqualsThePerDirectionCall) {
  constexpr size_t kCount = 257;
  Pcg32 rng(7, 3);
  std::vector<Vec3> wi(kCount), wo(kCount);
  std::vector<Vec2> u(kCount);
  std::vector<TexturePoint> at(kCount);
  for (size_t i = 0; i < kCount; ++i) {
    wi[i] = SquareToUniformSphere(Vec2(rng.NextFloat(), rng.NextFloat()));
    wo[i] = SquareToUniformSphere(Vec2(rng.NextFloat(), rng.NextFloat()));
    u[i] = Vec2(rng.NextFloat(), rng.NextFloat());
    at[i] = TexturePoint(Vec2(rng.NextFloat() * 3 - 1, rng.NextFloat() * 3 - 1), uint32_t(i), Vec2(0.2f, 0.3f));
  }
  for (const Bsdf& b : EveryKind()) {
    SCOPED_TRACE(std::string(BsdfTypeName(b.type)) + (b.two_sided ? " twosided" : "") +
                 (b.albedo.texture ? " textured" : ""));
    std::vector<Vec3> f(kCount);
    std::vector<float> pdf(kCount);
    std::vector<BsdfSample> s(kCount);
    std::vector<uint8_t> ok(kCount);
    b.EvalBatch(wi, wo, at, f);
    b.PdfBatch(wi, wo, at, pdf);
    b.SampleBatch(wi, u, at, s, ok);
    size_t sampled = 0;
    for (size_t i = 0; i < kCount; ++i) {
      ASSERT_TRUE(SameBits(f[i], b.Eval(wi[i], wo[i], at[i]))) << i;
      ASSERT_TRUE(SameBits(pdf[i], b.Pdf(wi[i], wo[i], at[i]))) << i;
      BsdfSample one;
      const bool one_ok = b.Sample(wi[i], u[i], at[i], &one);
      ASSERT_EQ(ok[i] != 0, one_ok) << i;
      ASSERT_TRUE(SameBits(s[i].wo, one.wo) && SameBits(s[i].weight, one.weight) && SameBits(s[i].pdf, one.pdf) &&
                  SameBits(s[i].eta, one.eta) && s[i].delta == one.delta)
          << i;
      sampled += one_ok;
    }
    // Directions were drawn on both sides: some samples must succeed (the comparison is not vacuous).
    EXPECT_GT(sampled, kCount / 4);
  }
}

}  // namespace
}  // namespace lanes
