// Mitsuba scenes with the dielectric family and plastics, end to end: the parameters reach
// the BSDF (names, defaults, textures, errors), a plastic sphere under a constant sky against a
// numerically integrated reference, and a thin pane transmitting its T of the light behind it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.h"
#include "harness/statistics.h"
#include "io/image_io.h"
#include "render/assembly/scene_loader.h"
#include "render/materials/relative_fresnel.h"
#include "render/materials/rough_plastic_terms.h"
#include "render/renderer.h"
#include "mitsuba_test_util.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::ExpectErrorWith;
using testing::LoadMitsuba;
using testing::TempDir;
using testing::WriteFile;

constexpr double kPiD = 3.14159265358979323846;

/// The BSDF of a sphere carrying `bsdf` (Mitsuba XML).
Bsdf SphereBsdf(const TempDir& dir, const std::string& bsdf) {
  Scene s = LoadMitsuba(dir, "<sensor type=\"perspective\"/><shape type=\"sphere\">" + bsdf + "</shape>");
  return s.bsdfs.back();
}

TEST(MitsubaDielectrics, ParametersReachTheBsdf) {
  TempDir dir;
  const Bsdf glass = SphereBsdf(dir, R"(<bsdf type="dielectric"/>)");
  EXPECT_EQ(glass.type, BsdfType::kDielectric);
  EXPECT_FLOAT_EQ(glass.int_ior, 1.5046f);  // bk7
  EXPECT_FLOAT_EQ(glass.ext_ior, 1.000277f);  // air
  const Bsdf water = SphereBsdf(dir, R"(<bsdf type="dielectric"><string name="int_ior" value="water"/>
  <float name="ext_ior" value="1.1"/><rgb name="specular_reflectance" value="0.5, 0.6, 0.7"/>
  <float name="specular_transmittance" value="0.25"/></bsdf>)");
  EXPECT_FLOAT_EQ(water.int_ior, 1.333f);
  EXPECT_FLOAT_EQ(water.ext_ior, 1.1f);
  EXPECT_EQ(water.specular_reflectance.value, Vec3(0.5f, 0.6f, 0.7f));
  EXPECT_EQ(water.specular_transmittance.value, Vec3(0.25f));
  const Bsdf thin = SphereBsdf(dir, R"(<bsdf type="thindielectric"><string name="int_ior" value="diamond"/></bsdf>)");
  EXPECT_EQ(thin.type, BsdfType::kThinDielectric);
  EXPECT_FLOAT_EQ(thin.int_ior, 2.419f);
  const Bsdf plastic = SphereBsdf(dir, R"(<bsdf type="plastic"/>)");
  EXPECT_EQ(plastic.type, BsdfType::kPlastic);
  EXPECT_FLOAT_EQ(plastic.int_ior, 1.49f);  // polypropylene
  EXPECT_FLOAT_EQ(plastic.ext_ior, 1.000277f);
  EXPECT_EQ(plastic.diffuse_reflectance.value, Vec3(0.5f));
  EXPECT_EQ(plastic.specular_reflectance.value, Vec3(1.0f));
  EXPECT_FALSE(plastic.nonlinear);
  const Bsdf shiny = SphereBsdf(dir, R"(<bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.1, 0.27, 0.36"/>
  <float name="int_ior" value="1.9"/><boolean name="nonlinear" value="true"/></bsdf>)");
  EXPECT_EQ(shiny.diffuse_reflectance.value, Vec3(0.1f, 0.27f, 0.36f));
  EXPECT_FLOAT_EQ(shiny.int_ior, 1.9f);
  EXPECT_TRUE(shiny.nonlinear);
  const Bsdf two = SphereBsdf(dir, R"(<bsdf type="twosided"><bsdf type="plastic"/></bsdf>)");
  EXPECT_TRUE(two.two_sided);
}

TEST(MitsubaDielectrics, TexturedFactorsAreLookedUp) {
  TempDir dir;
  RgbImage image{2, 1, {0.25f, 0.25f, 0.25f, 0.75f, 0.75f, 0.75f}};
  WriteExr(dir.File("t.exr"), image);
  const Bsdf b = SphereBsdf(dir, R"(<bsdf type="plastic"><texture type="bitmap" name="diffuse_reflectance">
  <string name="filename" value="t.exr"/></texture></bsdf>)");
  ASSERT_FALSE(b.diffuse_reflectance.IsConstant());
  EXPECT_NEAR(b.Albedo(TexturePoint(Vec2(0.25f, 0.5f))).x, 0.25f, 1e-5f);
  const Bsdf d = SphereBsdf(dir, R"(<bsdf type="dielectric"><texture type="bitmap" name="specular_transmittance">
  <string name="filename" value="t.exr"/></texture></bsdf>)");
  EXPECT_FALSE(d.specular_transmittance.IsConstant());
  BsdfSample s;
  ASSERT_TRUE(d.Sample(Vec3(0, 0, 1), Vec2(0.99f, 0.5f), TexturePoint(Vec2(0.75f, 0.5f)), &s));
  EXPECT_NEAR(s.weight.x * s.eta * s.eta, 0.75f, 1e-4f);  // refracted, the texture's right texel
}

TEST(MitsubaDielectrics, BadParametersAreRefusedWhereTheyAre) {
  TempDir dir;
  const std::string where = dir.File("m.xml") + ":3:";  // the bsdf's line (after <scene> and <shape>)
  auto load = [&](const std::string& bsdf) {
    return [&, bsdf] { LoadMitsuba(dir, "<sensor type=\"perspective\"/><shape type=\"sphere\">\n" + bsdf + "</shape>"); };
  };
  ExpectErrorWith(load(R"(<bsdf type="dielectric"><float name="eta" value="1.5"/></bsdf>)"), where, "'eta' is not a parameter");
  ExpectErrorWith(load(R"(<bsdf type="thindielectric"><string name="int_ior" value="unobtainium"/></bsdf>)"), where,
                  "unknown material 'unobtainium'");
  ExpectErrorWith(load(R"(<bsdf type="plastic"><float name="int_ior" value="-1"/></bsdf>)"), where, "positive index");
  ExpectErrorWith(load(R"(<bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.5, 1.5, 0.5"/></bsdf>)"), where,
                  "components in [0, 1]");
  ExpectErrorWith(load(R"(<bsdf type="dielectric"><float name="specular_reflectance" value="-0.1"/></bsdf>)"), where,
                  "components in [0, 1]");
  ExpectErrorWith(load(R"(<bsdf type="plastic"><string name="distribution" value="ggx"/></bsdf>)"), where,
                  "'distribution' is not a parameter");
  ExpectErrorWith(load("<bsdf type=\"dielectric\">\n<texture type=\"bitmap\" name=\"diffuse_reflectance\"/></bsdf>"),
                  dir.File("m.xml") + ":4:", "not a texturable parameter");
  ExpectErrorWith(load("<bsdf type=\"plastic\"><float name=\"diffuse_reflectance\" value=\"0.3\"/>\n"
                       "<texture type=\"bitmap\" name=\"diffuse_reflectance\"><string name=\"filename\" value=\"x.exr\"/></texture></bsdf>"),
                  dir.File("m.xml") + ":4:", "both as a value");
}

TEST(MitsubaDielectrics, RoughParametersReachTheBsdf) {
  TempDir dir;
  const Bsdf rd = SphereBsdf(dir, R"(<bsdf type="roughdielectric"/>)");
  EXPECT_EQ(rd.type, BsdfType::kRoughDielectric);
  EXPECT_EQ(rd.distribution, MicrofacetType::kBeckmann);
  EXPECT_EQ(rd.alpha_u.value, Vec3(0.1f));
  EXPECT_EQ(rd.alpha_v.value, Vec3(0.1f));
  EXPECT_TRUE(rd.sample_visible);
  EXPECT_FLOAT_EQ(rd.int_ior, 1.5046f);
  const Bsdf aniso = SphereBsdf(dir, R"(<bsdf type="roughdielectric"><string name="distribution" value="GGX"/>
  <float name="alpha_u" value="0.2"/><float name="alpha_v" value="0.4"/><boolean name="sample_visible" value="false"/>
  <string name="int_ior" value="water"/><rgb name="specular_transmittance" value="0.5, 0.5, 1"/></bsdf>)");
  EXPECT_EQ(aniso.distribution, MicrofacetType::kGgx);
  EXPECT_EQ(aniso.alpha_u.value, Vec3(0.2f));
  EXPECT_EQ(aniso.alpha_v.value, Vec3(0.4f));
  EXPECT_FALSE(aniso.sample_visible);
  EXPECT_TRUE(aniso.Anisotropic());
  EXPECT_EQ(aniso.specular_transmittance.value, Vec3(0.5f, 0.5f, 1.0f));
  const Bsdf rp = SphereBsdf(dir, R"(<bsdf type="roughplastic"><string name="distribution" value="ggx"/>
  <float name="alpha" value="0.3"/><boolean name="nonlinear" value="true"/></bsdf>)");
  EXPECT_EQ(rp.type, BsdfType::kRoughPlastic);
  EXPECT_EQ(rp.alpha_u.value, Vec3(0.3f));
  EXPECT_FLOAT_EQ(rp.int_ior, 1.49f);
  EXPECT_TRUE(rp.nonlinear);
  ASSERT_NE(rp.rough_plastic, nullptr);  // the coat's terms, computed when the BSDF is made
  EXPECT_GT(rp.rough_plastic->external_transmittance[63], 0.9f);
}

TEST(MitsubaDielectrics, BadRoughParametersAreRefused) {
  TempDir dir;
  const std::string where = dir.File("m.xml") + ":3:";
  auto load = [&](const std::string& bsdf) {
    return [&, bsdf] { LoadMitsuba(dir, "<sensor type=\"perspective\"/><shape type=\"sphere\">\n" + bsdf + "</shape>"); };
  };
  ExpectErrorWith(load(R"(<bsdf type="roughdielectric"><string name="distribution" value="phong"/></bsdf>)"), where,
                  "unknown microfacet distribution 'phong'");
  ExpectErrorWith(load(R"(<bsdf type="roughdielectric"><float name="alpha_u" value="0.2"/></bsdf>)"), where,
                  "both 'alpha_u' and 'alpha_v'");
  ExpectErrorWith(load(R"(<bsdf type="roughdielectric"><float name="alpha" value="0.2"/><float name="alpha_u" value="0.2"/>
  <float name="alpha_v" value="0.2"/></bsdf>)"), where, "either 'alpha' or");
  ExpectErrorWith(load(R"(<bsdf type="roughdielectric"><float name="alpha" value="-0.2"/></bsdf>)"), where, "'alpha' must be finite and >= 0");
  ExpectErrorWith(load(R"(<bsdf type="roughdielectric"><float name="int_ior" value="1.2"/><float name="ext_ior" value="1.2"/></bsdf>)"),
                  where, "int_ior and ext_ior to differ");
  ExpectErrorWith(load(R"(<bsdf type="roughplastic"><float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.3"/></bsdf>)"),
                  where, "isotropic");
  ExpectErrorWith(load("<bsdf type=\"roughplastic\">\n<texture type=\"bitmap\" name=\"alpha\"/></bsdf>"),
                  dir.File("m.xml") + ":4:", "not a texturable parameter");
  ExpectErrorWith(load(R"(<bsdf type="twosided"><bsdf type="roughdielectric"/></bsdf>)"), where, "takes only BSDFs without transmission");
}

/// Mean and standard error per pixel over `renders` renders with different seeds.
struct PixelStats {
  std::vector<double> mean, stderr_;
};
PixelStats RenderStats(const Scene& scene, int renders, int channel) {
  std::vector<RunningStats> stats;
  for (int r = 0; r < renders; ++r) {
    RenderOptions options;
    options.seed = uint64_t(100 + r);
    const RenderResult image = Render(scene, options);
    stats.resize(image.rgb.size() / 3);
    for (size_t p = 0; p < stats.size(); ++p) stats[p].Add(image.rgb[p * 3 + size_t(channel)]);
  }
  PixelStats out;
  for (const RunningStats& s : stats) {
    out.mean.push_back(s.mean);
    out.stderr_.push_back(std::sqrt(s.m2 / double(s.count - 1) / double(s.count)));
  }
  return out;
}

/// The exact Fresnel reflectance from air-side index n_e into n_i at incidence cosine c.
double Fresnel(double c, double n_e, double n_i) {
  const double s = n_e / n_i * std::sqrt(std::max(0.0, 1 - c * c));
  if (s >= 1) return 1;
  const double t = std::sqrt(1 - s * s);
  const double rs = (n_e * c - n_i * t) / (n_e * c + n_i * t), rp = (n_i * c - n_e * t) / (n_i * c + n_e * t);
  return 0.5 * (rs * rs + rp * rp);
}

/// The plastic's directional albedo at incidence cosine mu: what a convex object under a sky
/// of radiance 1 reflects. F(μ) + ρ/(1 − Fdr_int)·(1 − F(μ))/η² · ∫(1 − F(μo)) 2μo dμo, the
/// last integral numerically (midpoint rule), Fdr_int Mitsuba's fit as the model defines it.
double PlasticAlbedo(double mu, double rho, double n_i, double n_e, bool drop_eta2 = false) {
  static double cached_escape = -1, cached_n = 0;
  if (cached_n != n_i) {
    double sum = 0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
      const double m = (k + 0.5) / n;
      sum += (1 - Fresnel(m, n_e, n_i)) * 2 * m / n;
    }
    cached_escape = sum;
    cached_n = n_i;
  }
  const double eta = n_i / n_e, fdr = FresnelDiffuseReflectance(float(1 / eta)), f = Fresnel(mu, n_e, n_i);
  return f + rho / (1 - fdr) * (1 - f) * cached_escape / (drop_eta2 ? 1.0 : eta * eta);
}

TEST(MitsubaDielectrics, PlasticSphereUnderAConstantSkyMatchesTheIntegratedAlbedo) {
  // An orthographic view of the unit sphere: the film point (x, y) sees the sphere at incidence
  // cosine sqrt(1 − x² − y²), and a convex surface sees only the sky, so the pixel is the mean
  // of the directional albedo over its footprint (box filter).
  TempDir dir;
  constexpr int kRes = 12;
  const Vec3 rho(0.2f, 0.5f, 0.8f);
  Scene s = LoadMitsuba(dir, R"(<integrator type="path"/>
<sensor type="orthographic">
  <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
  <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
  <film type="hdrfilm"><integer name="width" value="12"/><integer name="height" value="12"/><rfilter type="box"/></film></sensor>
<shape type="sphere"><bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.2, 0.5, 0.8"/>
  <float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf></shape>
<emitter type="constant"><float name="radiance" value="1"/></emitter>)");
  s.BuildAccel();
  for (int channel : {0, 2}) {
    const PixelStats stats = RenderStats(s, 16, channel);
    double bias = 0, var = 0;
    int pixels = 0, wrong_model_rejects = 0;
    for (int j = 0; j < kRes; ++j)
      for (int i = 0; i < kRes; ++i) {
        const double x0 = 2.0 * i / kRes - 1, y0 = 2.0 * j / kRes - 1, w = 2.0 / kRes;
        const double far_x = std::max(std::fabs(x0), std::fabs(x0 + w)), far_y = std::max(std::fabs(y0), std::fabs(y0 + w));
        if (far_x * far_x + far_y * far_y > 0.9) continue;  // only pixels wholly on the sphere, off the rim
        double ref = 0, wrong = 0;
        const int n = 24;
        for (int a = 0; a < n; ++a)
          for (int b = 0; b < n; ++b) {
            const double x = x0 + w * (a + 0.5) / n, y = y0 + w * (b + 0.5) / n;
            const double mu = std::sqrt(1 - x * x - y * y);
            ref += PlasticAlbedo(mu, rho[channel], 1.5, 1.0) / (n * n);
            wrong += PlasticAlbedo(mu, rho[channel], 1.5, 1.0, /*drop_eta2=*/true) / (n * n);
          }
        const size_t p = size_t(j * kRes + i);
        const double se = stats.stderr_[p];
        EXPECT_NEAR(stats.mean[p], ref, 5 * se + 1e-4) << "pixel " << i << "," << j << " channel " << channel;
        wrong_model_rejects += std::fabs(stats.mean[p] - wrong) > 5 * se;
        bias += stats.mean[p] - ref;
        var += se * se;
        ++pixels;
      }
    ASSERT_GT(pixels, 40);
    EXPECT_NEAR(bias / pixels, 0.0, 4 * std::sqrt(var) / pixels) << "channel " << channel;
    // The test can fail: a model without the 1/η² of the coat is told apart at every pixel.
    EXPECT_EQ(wrong_model_rejects, pixels);
  }
}

/// The plastic's diffuse BRDF times cos θo for light arriving at cosine mu_o and seen at
/// cosine mu_i (its coat is a delta lobe, which a delta light never reaches):
/// ρ/(1 − Fdr_int)·(1 − F(μi))(1 − F(μo))·μo/(π η²), Mitsuba's linear plastic.
double PlasticDiffuseCos(double mu_i, double mu_o, double rho, double n_i, double n_e, bool drop_exit = false) {
  if (mu_i <= 0 || mu_o <= 0) return 0;
  const double eta = n_i / n_e, fdr = FresnelDiffuseReflectance(float(1 / eta));
  const double exit = drop_exit ? 1.0 : 1 - Fresnel(mu_o, n_e, n_i);
  return rho / (1 - fdr) * (1 - Fresnel(mu_i, n_e, n_i)) * exit * mu_o / (M_PI * eta * eta);
}

TEST(MitsubaDielectrics, PlasticSphereUnderADirectionalLightMatchesTheIntegratedReference) {
  // The orthographic view of the unit sphere again, lit only by a directional light: a convex
  // surface sees no other surface, its BSDF-sampled rays escape to nothing, so a pixel is the
  // mean over its footprint of f·cos θo·E at the sphere point there (box filter), integrated
  // numerically below.
  TempDir dir;
  constexpr int kRes = 12;
  const Vec3 rho(0.2f, 0.5f, 0.8f);
  const double irradiance = 3.0;
  // Toward the light: up and toward the camera, in the x = 0 plane, so the image is mirror
  // symmetric left to right and only its up (world +y, the look-at's up) matters.
  const Vec3 to_light = Normalize(Vec3(0.0f, 0.5f, 0.866f));
  const std::string travel = std::to_string(-to_light.x) + ", " + std::to_string(-to_light.y) + ", " +
                             std::to_string(-to_light.z);
  Scene s = LoadMitsuba(dir, R"(<integrator type="path"/>
<sensor type="orthographic">
  <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
  <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
  <film type="hdrfilm"><integer name="width" value="12"/><integer name="height" value="12"/><rfilter type="box"/></film></sensor>
<shape type="sphere"><bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.2, 0.5, 0.8"/>
  <float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf></shape>
<emitter type="directional"><float name="irradiance" value="3"/><vector name="direction" value=")" + travel + R"("/></emitter>)");
  s.BuildAccel();
  for (int channel : {0, 2}) {
    const PixelStats stats = RenderStats(s, 8, channel);
    int pixels = 0, lit = 0, wrong_model_rejects = 0;
    for (int j = 0; j < kRes; ++j)
      for (int i = 0; i < kRes; ++i) {
        // Row j = 0 is the image's top, world y from 1 − 2/kRes to 1.
        const double x0 = 2.0 * i / kRes - 1, y0 = 1 - 2.0 * (j + 1) / kRes, w = 2.0 / kRes;
        const double far_x = std::max(std::fabs(x0), std::fabs(x0 + w)), far_y = std::max(std::fabs(y0), std::fabs(y0 + w));
        if (far_x * far_x + far_y * far_y > 0.9) continue;  // only pixels wholly on the sphere, off the rim
        double ref = 0, wrong = 0;
        const int n = 24;
        for (int a = 0; a < n; ++a)
          for (int b = 0; b < n; ++b) {
            const double x = x0 + w * (a + 0.5) / n, y = y0 + w * (b + 0.5) / n;
            const double nz = std::sqrt(1 - x * x - y * y);
            const double mu_o = x * to_light.x + y * to_light.y + nz * to_light.z;
            ref += irradiance * PlasticDiffuseCos(nz, mu_o, rho[channel], 1.5, 1.0) / (n * n);
            wrong += irradiance * PlasticDiffuseCos(nz, mu_o, rho[channel], 1.5, 1.0, /*drop_exit=*/true) / (n * n);
          }
        const size_t p = size_t(j * kRes + i);
        const double se = stats.stderr_[p];
        EXPECT_NEAR(stats.mean[p], ref, 5 * se + 1e-4 + 1e-3 * ref) << "pixel " << i << "," << j << " channel " << channel;
        wrong_model_rejects += std::fabs(stats.mean[p] - wrong) > 5 * se + 1e-4 + 1e-3 * ref;
        ++pixels;
        lit += ref > 0.01;
      }
    ASSERT_GT(pixels, 40);
    ASSERT_GT(lit, 20);  // most of the disk faces the light: the comparison is not of zeros
    // The test can fail: a model without the light's Fresnel transmission into the coat is
    // told apart at most lit pixels.
    EXPECT_GT(wrong_model_rejects, lit / 2);
  }
}

/// The mean of the given columns of an image's green channel.
double ColumnsMean(const RenderResult& r, int width, int from, int to) {
  double sum = 0;
  int count = 0;
  for (size_t p = 0; p < r.rgb.size() / 3; ++p) {
    const int x = int(p % size_t(width));
    if (x < from || x >= to) continue;
    sum += r.rgb[p * 3 + 1];
    ++count;
  }
  return sum / count;
}

TEST(MitsubaDielectrics, ThinPaneTransmitsItsTOfTheLightBehindIt) {
  // An orthographic view through a pane tilted by `tilt` about y at a light of radiance 1 that
  // fills the half x > 0 behind it: the pane passes T = 1 − 2R/(1 + R) of it, undeflected (the
  // other half stays black), times specular_transmittance; what it reflects leaves the scene.
  TempDir dir;
  for (double tilt : {0.0, 35.0})
    for (double factor : {1.0, 0.5}) {
      Scene s = LoadMitsuba(dir, R"(<integrator type="path"/>
<sensor type="orthographic">
  <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
  <sampler type="independent"><integer name="sample_count" value="256"/></sampler>
  <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/><rfilter type="box"/></film></sensor>
<shape type="rectangle"><transform name="to_world"><scale value="3"/><rotate y="1" angle=")" +
                                     std::to_string(tilt) + R"("/></transform>
  <bsdf type="thindielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/>
    <float name="specular_transmittance" value=")" + std::to_string(factor) + R"("/></bsdf></shape>
<shape type="rectangle"><transform name="to_world"><scale value="5"/><translate x="5" z="-3"/></transform>
  <emitter type="area"><float name="radiance" value="1"/></emitter></shape>)");
      s.BuildAccel();
      const RenderResult r = Render(s, RenderOptions{});
      const double c = std::cos(tilt * kPiD / 180), R = Fresnel(c, 1.0, 1.5), t = 1 - 2 * R / (1 + R);
      const double n = 256.0 * 8 * 4;  // samples in half the image
      // The camera's x axis is world −x (Mitsuba's look-at): columns 4..7 see x > 0.
      EXPECT_NEAR(ColumnsMean(r, 8, 4, 8), factor * t, factor * 4 * std::sqrt(t * (1 - t) / n)) << tilt << " " << factor;
      EXPECT_EQ(ColumnsMean(r, 8, 0, 4), 0.0) << tilt;
    }
}

}  // namespace
}  // namespace lanes
