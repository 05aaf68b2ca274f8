// LightSet with area, point and distantdisk emitters: sampling densities agree with the
// densities integrators query for MIS, Monte Carlo irradiance matches closed forms, photon
// flux is unbiased, and uniform selection shows in every density.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/rng.h"
#include "core/transform.h"
#include "geometry/mesh_soa.h"
#include "light_test_util.h"
#include "render/lights/emitter.h"

namespace lanes {
namespace {

using testing::DownFacingSquare;
using testing::MakeMesh;
using testing::MeanMatches;
using testing::UnitBounds;
using testing::PolygonIrradiance;

EmitterDesc AreaDesc(Vec3 radiance, uint32_t mesh) {
  EmitterDesc d;
  d.type = EmitterType::kArea;
  d.radiance = radiance;
  d.mesh = mesh;
  return d;
}

EmitterDesc PointDesc(Vec3 position, Vec3 power) {
  EmitterDesc d;
  d.type = EmitterType::kPoint;
  d.position = position;
  d.power = power;
  return d;
}

EmitterDesc DiskDesc(Vec3 radiance, float theta_a, const Matrix4& to_world = Matrix4::Identity()) {
  EmitterDesc d;
  d.type = EmitterType::kDistantDisk;
  d.radiance = radiance;
  d.theta_a = theta_a;
  EXPECT_TRUE(Transform::FromMatrix(to_world, &d.to_world));
  return d;
}

/// Σ value·max(0, n·wi) / n over light samples: the estimator of irradiance (red channel).
RunningStats IrradianceEstimate(const LightSet& lights, Vec3 x, Vec3 n, int samples, uint64_t seed) {
  Pcg32 rng(seed, 7);
  RunningStats s;
  for (int i = 0; i < samples; ++i) {
    const float u_select = rng.NextFloat();
    const Vec2 u(rng.NextFloat(), rng.NextFloat());
    const LightSample ls = lights.Sample(x, u_select, u);
    s.Add(double(ls.value.x) * std::max(0.0f, Dot(n, ls.wi)));
  }
  return s;
}

TEST(AreaLight, IrradianceMatchesLambertsPolygonFormula) {
  // A square light above the origin, and a receiver normal tilted a little (the whole square
  // stays above its horizon, so the unclipped formula holds).
  const std::vector<MeshSoA> meshes = {DownFacingSquare(-0.5f, 1.0f, -0.7f, 0.4f, 1.5f)};
  const LightSet lights = LightSet::Build({AreaDesc(Vec3(2.0f, 1.0f, 0.5f), 0)}, meshes, UnitBounds());
  const std::vector<Vec3> polygon = {
      {-0.5f, -0.7f, 1.5f}, {-0.5f, 0.4f, 1.5f}, {1.0f, 0.4f, 1.5f}, {1.0f, -0.7f, 1.5f}};
  for (Vec3 n : {Vec3(0, 0, 1), Normalize(Vec3(0.3f, -0.2f, 1.0f))}) {
    const Vec3 x(0.1f, 0.2f, 0.0f);
    const RunningStats s = IrradianceEstimate(lights, x, n, 100000, 1);
    EXPECT_TRUE(MeanMatches(s, PolygonIrradiance(polygon, x, n, 2.0)));
  }
}

TEST(AreaLight, TriangleIrradianceAndBackSideIsDark) {
  const std::vector<Vec3> tri = {{-1.0f, -0.5f, 2.0f}, {0.2f, 1.0f, 2.0f}, {1.0f, -0.8f, 2.0f}};
  const Vec3 gn = Cross(tri[1] - tri[0], tri[2] - tri[0]);
  ASSERT_LT(gn.z, 0.0f);  // faces the origin
  const std::vector<MeshSoA> front = {MakeMesh({tri[0], tri[1], tri[2]}, {{0, 1, 2}})};
  const std::vector<MeshSoA> back = {MakeMesh({tri[0], tri[1], tri[2]}, {{0, 2, 1}})};
  const LightSet lit = LightSet::Build({AreaDesc(Vec3(3.0f), 0)}, front, UnitBounds());
  const LightSet dark = LightSet::Build({AreaDesc(Vec3(3.0f), 0)}, back, UnitBounds());
  const Vec3 x(0.0f), n(0, 0, 1);
  EXPECT_TRUE(MeanMatches(IrradianceEstimate(lit, x, n, 100000, 2), PolygonIrradiance(tri, x, n, 3.0)));
  const RunningStats s = IrradianceEstimate(dark, x, n, 1000, 3);
  EXPECT_EQ(s.mean, 0.0);
  // Back-side samples are valid zero samples: a direction and a density, no light.
  const LightSample ls = dark.Sample(x, 0.5f, Vec2(0.3f, 0.6f));
  EXPECT_GT(ls.pdf, 0.0f);
  EXPECT_EQ(ls.value, Vec3(0.0f));
}

TEST(AreaLight, SamplePdfEqualsAreaPdfAndHitsTheSurface) {
  const std::vector<MeshSoA> meshes = {DownFacingSquare(-1, 1, -2, 0.5f, 1.0f), DownFacingSquare(3, 4, 0, 1, 0.5f)};
  const LightSet lights = LightSet::Build({AreaDesc(Vec3(1.0f), 1)}, meshes, UnitBounds());
  EXPECT_FALSE(lights.IsEmissive(0));
  EXPECT_TRUE(lights.IsEmissive(1));
  EXPECT_FALSE(lights.IsEmissive(7));
  EXPECT_FALSE(lights.HasEnvironment());
  Pcg32 rng(11, 1);
  const Vec3 x(0.3f, -0.2f, -0.4f);
  for (int i = 0; i < 1000; ++i) {
    const LightSample ls = lights.Sample(x, rng.NextFloat(), Vec2(rng.NextFloat(), rng.NextFloat()));
    const Vec3 p = x + ls.wi * ls.distance;
    EXPECT_NEAR(p.z, 0.5f, 1e-5f);
    EXPECT_GE(p.x, 3.0f - 1e-5f);
    EXPECT_LE(p.x, 4.0f + 1e-5f);
    EXPECT_NEAR(Length(ls.wi), 1.0f, 1e-5f);
    EXPECT_FALSE(ls.delta);
    const float pdf = lights.AreaPdf(1, x, p, Vec3(0, 0, -1));
    EXPECT_NEAR(ls.pdf, pdf, 1e-4f * pdf);
    // value = L / pdf, and AreaRadiance agrees about which side emits.
    EXPECT_NEAR(ls.value.x, lights.AreaRadiance(1, Vec3(0, 0, -1), -ls.wi).x / pdf, 1e-4f * ls.value.x);
  }
  EXPECT_EQ(lights.AreaPdf(0, x, Vec3(0, 0, 1), Vec3(0, 0, -1)), 0.0f);
  EXPECT_EQ(lights.AreaRadiance(0, Vec3(0, 0, -1), Vec3(0, 0, -1)), Vec3(0.0f));
  EXPECT_EQ(lights.AreaRadiance(1, Vec3(0, 0, -1), Vec3(0, 0, -1)), Vec3(1.0f));
  EXPECT_EQ(lights.AreaRadiance(1, Vec3(0, 0, -1), Vec3(0, 0, 1)), Vec3(0.0f));
}

TEST(AreaLight, VertexNormalsDecideTheSideAndTheDensity) {
  // The geometric normal faces down (−z); the vertex normals, tilted, face up. The shading
  // normal decides (Nori's convention), so a point below sees nothing and one above sees light.
  const Vec3 ns = Normalize(Vec3(0.4f, 0.0f, 1.0f));
  MeshSoA m = DownFacingSquare(-1, 1, -1, 1, 0.0f);
  for (int i = 0; i < 4; ++i) m.nx.push_back(ns.x), m.ny.push_back(ns.y), m.nz.push_back(ns.z);
  const LightSet lights = LightSet::Build({AreaDesc(Vec3(1.0f), 0)}, {m}, UnitBounds());
  const Vec3 below(0.2f, 0.1f, -1.0f), above(0.2f, 0.1f, 1.0f);
  Pcg32 rng(5, 5);
  for (int i = 0; i < 200; ++i) {
    const Vec2 u(rng.NextFloat(), rng.NextFloat());
    EXPECT_EQ(lights.Sample(below, 0.0f, u).value, Vec3(0.0f));
    const LightSample ls = lights.Sample(above, 0.0f, u);
    ASSERT_GT(ls.value.x, 0.0f);
    const float pdf = lights.AreaPdf(0, above, above + ls.wi * ls.distance, ns);
    EXPECT_NEAR(ls.pdf, pdf, 1e-4f * pdf);
    const float cos_light = std::fabs(Dot(ns, ls.wi));
    EXPECT_NEAR(pdf, ls.distance * ls.distance / (4.0f * cos_light), 1e-3f * pdf);
  }
}

TEST(AreaLight, EdgeOnPointIsAZeroSample) {
  // The reference point lies in the light's plane: every sampled point is seen edge-on.
  const LightSet lights = LightSet::Build({AreaDesc(Vec3(1.0f), 0)}, {DownFacingSquare(0, 1, 0, 1, 0)}, UnitBounds());
  const LightSample ls = lights.Sample(Vec3(-1, 0.5f, 0), 0.0f, Vec2(0.4f, 0.4f));
  EXPECT_EQ(ls.pdf, 0.0f);
  EXPECT_EQ(ls.value, Vec3(0.0f));
  EXPECT_TRUE(IsFinite(ls.wi));
  EXPECT_EQ(lights.AreaPdf(0, Vec3(-1, 0.5f, 0), Vec3(0.5f, 0.5f, 0), Vec3(0, 0, -1)), 0.0f);
}

TEST(AreaLight, ZeroAreaMeshIsAnErrorAtTheEmitter) {
  EmitterDesc d = AreaDesc(Vec3(1.0f), 0);
  d.location = SourceLocation{"scene.xml", 12, 5};
  const MeshSoA line = MakeMesh({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1, 2}});
  try {
    LightSet::Build({d}, {line}, UnitBounds());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scene.xml:12:5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no surface area"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LightSet::Build({d}, {MakeMesh({}, {})}, UnitBounds()), Error);
}

TEST(AreaLight, PhotonsCarryTheLightsFlux) {
  // Φ = π·L·A for a one-sided Lambertian emitter; directions are cosine-distributed about n
  // (mean cos θ = 2/3) and leave from the surface.
  const std::vector<MeshSoA> meshes = {DownFacingSquare(-1, 2, 0, 1, 3.0f)};
  const LightSet lights = LightSet::Build({AreaDesc(Vec3(2.0f, 1.0f, 0.0f), 0)}, meshes, UnitBounds());
  Pcg32 rng(3, 3);
  RunningStats power, cosine;
  for (int i = 0; i < 20000; ++i) {
    const PhotonSample p = lights.SamplePhoton(rng.NextFloat(), Vec2(rng.NextFloat(), rng.NextFloat()),
                                               Vec2(rng.NextFloat(), rng.NextFloat()));
    power.Add(p.power.x);
    cosine.Add(-p.direction.z);
    ASSERT_NEAR(p.origin.z, 3.0f, 1e-5f);
    ASSERT_NEAR(Length(p.direction), 1.0f, 1e-5f);
  }
  EXPECT_TRUE(MeanMatches(power, kPi * 2.0 * 3.0));
  EXPECT_TRUE(MeanMatches(cosine, 2.0 / 3.0));
}

TEST(PointLight, IrradianceIsIntensityCosOverDistanceSquared) {
  const Vec3 position(1.0f, 2.0f, 3.0f), power(40.0f, 20.0f, 10.0f);
  const LightSet lights = LightSet::Build({PointDesc(position, power)}, {}, UnitBounds());
  const Vec3 x(0.5f, -0.5f, 0.0f), n(0, 0, 1);
  const LightSample ls = lights.Sample(x, 0.3f, Vec2(0.1f, 0.9f));
  EXPECT_TRUE(ls.delta);
  EXPECT_EQ(ls.pdf, 0.0f);
  const Vec3 d = position - x;
  EXPECT_NEAR(ls.distance, Length(d), 1e-5f);
  EXPECT_NEAR(Dot(ls.wi, Normalize(d)), 1.0f, 1e-6f);
  const float exact = 40.0f / (4.0f * kPi) * Dot(n, Normalize(d)) / Dot(d, d);
  EXPECT_NEAR(ls.value.x * Dot(n, ls.wi), exact, 1e-5f * exact);
  EXPECT_NEAR(ls.value.y, 0.5f * ls.value.x, 1e-6f * ls.value.x);
}

TEST(PointLight, PhotonsCarryThePowerInUniformDirections) {
  const LightSet lights = LightSet::Build({PointDesc(Vec3(1, 1, 1), Vec3(5.0f))}, {}, UnitBounds());
  Pcg32 rng(9, 9);
  RunningStats z, z2;
  for (int i = 0; i < 20000; ++i) {
    const PhotonSample p = lights.SamplePhoton(rng.NextFloat(), Vec2(rng.NextFloat(), rng.NextFloat()),
                                               Vec2(rng.NextFloat(), rng.NextFloat()));
    ASSERT_EQ(p.power, Vec3(5.0f));
    ASSERT_EQ(p.origin, Vec3(1.0f));
    z.Add(p.direction.z);
    z2.Add(p.direction.x * p.direction.x);
  }
  EXPECT_TRUE(MeanMatches(z, 0.0));         // uniform on the sphere: E[z] = 0,
  EXPECT_TRUE(MeanMatches(z2, 1.0 / 3.0));  // E[x²] = 1/3
}

TEST(DistantDisk, ConeAboutTheNormalGivesPiLSinSquared) {
  // toWorld turns the cone's axis from +z to +y, the receiver's normal.
  const Matrix4 to_world = RotateMatrix(-90.0, Vec3(1, 0, 0));
  for (float theta_a : {10.0f, 30.0f, 75.0f}) {
    const LightSet lights = LightSet::Build({DiskDesc(Vec3(2.0f), theta_a, to_world)}, {}, UnitBounds());
    EXPECT_TRUE(lights.HasEnvironment());
    const double s = std::sin(theta_a * kPi / 180.0);
    EXPECT_TRUE(MeanMatches(IrradianceEstimate(lights, Vec3(0.0f), Vec3(0, 1, 0), 20000, 4), 2.0 * kPi * s * s));
  }
  // The whole sphere: a constant environment, irradiance π·L on any surface.
  const LightSet full = LightSet::Build({DiskDesc(Vec3(2.0f), 180.0f)}, {}, UnitBounds());
  EXPECT_TRUE(MeanMatches(IrradianceEstimate(full, Vec3(0.0f), Normalize(Vec3(1, -2, 0.5f)), 100000, 5), 2.0 * kPi));
}

TEST(DistantDisk, SamplesAreInTheConeWithTheBackgroundPdf) {
  const Matrix4 to_world = RotateMatrix(35.0, Normalize(Vec3(1, 1, 0)));
  const LightSet lights = LightSet::Build({DiskDesc(Vec3(1.0f), 20.0f, to_world)}, {}, UnitBounds());
  Transform t;
  ASSERT_TRUE(Transform::FromMatrix(to_world, &t));
  const Vec3 axis = Normalize(t.ApplyVector(Vec3(0, 0, 1)));
  const float expected_pdf = 1.0f / (2.0f * kPi * (1.0f - std::cos(20.0f * kPi / 180.0f)));
  Pcg32 rng(2, 2);
  for (int i = 0; i < 1000; ++i) {
    const LightSample ls = lights.Sample(Vec3(5.0f), rng.NextFloat(), Vec2(rng.NextFloat(), rng.NextFloat()));
    EXPECT_EQ(ls.distance, std::numeric_limits<float>::infinity());
    EXPECT_GE(Dot(ls.wi, axis), std::cos(20.0f * kPi / 180.0f) - 1e-6f);
    EXPECT_NEAR(ls.pdf, expected_pdf, 1e-4f * expected_pdf);
    EXPECT_NEAR(lights.BackgroundPdf(ls.wi), ls.pdf, 1e-4f * expected_pdf);
    EXPECT_NEAR(ls.value.x, 1.0f / expected_pdf, 1e-4f / expected_pdf);
  }
  EXPECT_EQ(lights.Background(axis), Vec3(1.0f));
  EXPECT_EQ(lights.Background(-axis), Vec3(0.0f));
  EXPECT_EQ(lights.BackgroundPdf(-axis), 0.0f);
}

/// ∫ pdf dω over the sphere by the midpoint rule in (z, φ), where dω = dz dφ.
double IntegrateOverSphere(const LightSet& lights, int nz, int nphi) {
  double sum = 0;
  for (int i = 0; i < nz; ++i) {
    const double z = -1.0 + (i + 0.5) * 2.0 / nz, r = std::sqrt(1.0 - z * z);
    for (int j = 0; j < nphi; ++j) {
      const double phi = (j + 0.5) * 2.0 * M_PI / nphi;
      sum += lights.BackgroundPdf(Vec3(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z)));
    }
  }
  return sum * (2.0 / nz) * (2.0 * M_PI / nphi);
}

TEST(DistantDisk, BackgroundPdfIntegratesToOne) {
  const Matrix4 to_world = RotateMatrix(50.0, Normalize(Vec3(0.2f, 1, 0.3f)));
  for (float theta_a : {40.0f, 120.0f, 180.0f}) {
    const LightSet lights = LightSet::Build({DiskDesc(Vec3(1.0f), theta_a, to_world)}, {}, UnitBounds());
    // The cone's edge cuts grid cells: the error is about the edge's share of the cells.
    EXPECT_NEAR(IntegrateOverSphere(lights, 800, 800), 1.0, 5e-3) << theta_a;
  }
}

TEST(DistantDisk, PhotonFluxThroughTheSceneSphere) {
  // Flux entering a sphere of radius R from radiance L over a cone of solid angle Ω: πR²·L·Ω.
  BBox bounds;
  bounds.Extend(Vec3(1, 2, 3));
  bounds.Extend(Vec3(3, 4, 5));
  const Vec3 center(2, 3, 4);
  const float radius = std::sqrt(3.0f);
  const float theta_a = 60.0f;
  const LightSet lights = LightSet::Build({DiskDesc(Vec3(1.5f), theta_a)}, {}, bounds);
  Pcg32 rng(8, 8);
  RunningStats power;
  for (int i = 0; i < 10000; ++i) {
    const PhotonSample p = lights.SamplePhoton(rng.NextFloat(), Vec2(rng.NextFloat(), rng.NextFloat()),
                                               Vec2(rng.NextFloat(), rng.NextFloat()));
    power.Add(p.power.x);
    // Arrives from inside the cone about +z, i.e. travels against it; starts outside the sphere
    // and aims through it.
    ASSERT_LE(-p.direction.z, 1.0f);
    ASSERT_GE(-p.direction.z, std::cos(theta_a * kPi / 180.0f) - 1e-5f);
    const Vec3 to_center = center - p.origin;
    ASSERT_GE(Length(to_center), radius * (1 - 1e-5f));
    ASSERT_GT(Dot(to_center, p.direction), 0.0f);
    ASSERT_LE(Length(to_center - p.direction * Dot(to_center, p.direction)), radius * (1 + 1e-5f));
  }
  const double solid_angle = 2.0 * M_PI * (1.0 - std::cos(theta_a * M_PI / 180.0));
  EXPECT_TRUE(MeanMatches(power, M_PI * radius * radius * 1.5 * solid_angle));
}

TEST(LightSet, UniformSelectionShowsInEveryDensity) {
  const std::vector<MeshSoA> meshes = {DownFacingSquare(-1, 1, -1, 1, 2.0f)};
  const LightSet one = LightSet::Build({AreaDesc(Vec3(1.0f), 0)}, meshes, UnitBounds());
  const LightSet three =
      LightSet::Build({PointDesc(Vec3(0, 0, 5), Vec3(8.0f)), AreaDesc(Vec3(1.0f), 0), DiskDesc(Vec3(0.5f), 180.0f)},
                      meshes, UnitBounds());
  EXPECT_EQ(one.size(), 1u);
  EXPECT_EQ(three.size(), 3u);
  const Vec3 x(0.1f, 0.0f, 0.0f), p(0.3f, -0.4f, 2.0f), nl(0, 0, -1);
  EXPECT_NEAR(three.AreaPdf(0, x, p, nl), one.AreaPdf(0, x, p, nl) / 3.0f, 1e-6f * one.AreaPdf(0, x, p, nl));
  EXPECT_NEAR(three.BackgroundPdf(Vec3(0, 1, 0)), 1.0f / (4.0f * kPi) / 3.0f, 1e-6f);
  // u_select in [1/3, 2/3) picks the area light: the same point as the lone light, a third of
  // its density, three times its value.
  const LightSample a = one.Sample(x, 0.0f, Vec2(0.25f, 0.75f));
  const LightSample b = three.Sample(x, 0.5f, Vec2(0.25f, 0.75f));
  EXPECT_NEAR(b.pdf, a.pdf / 3.0f, 1e-6f * a.pdf);
  EXPECT_NEAR(b.value.x, a.value.x * 3.0f, 1e-5f * a.value.x);
  const LightSample point = three.Sample(x, 0.1f, Vec2(0.25f, 0.75f));
  EXPECT_TRUE(point.delta);
  EXPECT_NEAR(point.value.x, 3.0f * 8.0f / (4.0f * kPi) / Dot(Vec3(0, 0, 5) - x, Vec3(0, 0, 5) - x), 1e-5f);
  // Irradiance is the sum of the three, whatever the selection does.
  const Vec3 n(0, 0, 1);
  const std::vector<Vec3> square = {{-1, -1, 2}, {-1, 1, 2}, {1, 1, 2}, {1, -1, 2}};
  const Vec3 dp = Vec3(0, 0, 5) - x;
  const double exact =
      8.0 / (4.0 * M_PI) * Dot(n, Normalize(dp)) / Dot(dp, dp) + PolygonIrradiance(square, x, n, 1.0) + M_PI * 0.5;
  EXPECT_TRUE(MeanMatches(IrradianceEstimate(three, x, n, 200000, 6), exact));
  // Total photon flux: Φ_point + π·L·A + πR²·L·4π.
  Pcg32 rng(10, 10);
  RunningStats power;
  for (int i = 0; i < 100000; ++i)
    power.Add(three
                  .SamplePhoton(rng.NextFloat(), Vec2(rng.NextFloat(), rng.NextFloat()),
                                Vec2(rng.NextFloat(), rng.NextFloat()))
                  .power.x);
  const double r2 = 3.0;  // half the diagonal of [-1, 1]³, squared
  EXPECT_TRUE(MeanMatches(power, 8.0 + M_PI * 4.0 + M_PI * r2 * 0.5 * 4.0 * M_PI));
}

TEST(LightSet, EmptySetGivesZeroSamples) {
  const LightSet none = LightSet::Build({}, {}, BBox());
  EXPECT_TRUE(none.empty());
  EXPECT_FALSE(none.HasEnvironment());
  EXPECT_EQ(none.Sample(Vec3(0.0f), 0.5f, Vec2(0.5f, 0.5f)).value, Vec3(0.0f));
  EXPECT_EQ(none.Background(Vec3(0, 0, 1)), Vec3(0.0f));
  EXPECT_EQ(none.BackgroundPdf(Vec3(0, 0, 1)), 0.0f);
  EXPECT_EQ(none.SamplePhoton(0.5f, Vec2(0.5f, 0.5f), Vec2(0.5f, 0.5f)).power, Vec3(0.0f));
}

}  // namespace
}  // namespace lanes
