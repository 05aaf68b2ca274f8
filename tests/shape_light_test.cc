// Area emitters on analytic shapes: uniform area sampling of the sphere, disk and tube, the
// irradiance their samples estimate against closed forms, the densities Sample and AreaPdf
// agree on, and a sphere light seen by the camera at its radiance.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "geometry/obj_loader.h"
#include "render/assembly/scene.h"
#include "render/assembly/scene_loader.h"
#include "render/lights/emitter.h"
#include "render/renderer.h"
#include "tests/light_test_util.h"
#include "tests/test_util.h"

namespace lanes {
namespace {

using namespace testing;

/// An area emitter on analytic shape `shape`.
EmitterDesc AreaOn(int32_t shape, float radiance) {
  EmitterDesc e;
  e.type = EmitterType::kArea;
  e.radiance = Vec3(radiance);
  e.shape = shape;
  return e;
}

/// The irradiance the light set's samples estimate at x (normal n), and the check that each
/// sample's density is the one AreaPdf gives its point (normal from `normal_at`).
template <typename NormalAt>
RunningStats Irradiance(const LightSet& lights, Vec3 x, Vec3 n, NormalAt normal_at, int count) {
  Pcg32 rng(9, 11);
  RunningStats e;
  int checked = 0;
  for (int i = 0; i < count; ++i) {
    const LightSample s = lights.Sample(x, rng.NextFloat(), {rng.NextFloat(), rng.NextFloat()});
    const float cos_x = std::max(0.0f, Dot(s.wi, n));
    e.Add(s.pdf > 0 ? double(s.value.x) * cos_x : 0.0);
    if (s.pdf > 0 && checked < 200) {
      const Vec3 p = x + s.wi * s.distance;
      EXPECT_NEAR(lights.AreaPdf(0, x, p, normal_at(p)), s.pdf, 1e-3f * s.pdf);
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  return e;
}

TEST(ShapeLights, SphereLightGivesItsClosedFormIrradiance) {
  // A sphere of radius R and radiance L whose centre is at distance d along the receiver's
  // normal: E = pi L (R / d)^2.
  const std::vector<AnalyticShape> shapes = {AnalyticShape::Sphere({0, 0, 3}, 0.8f)};
  const LightSet lights = LightSet::Build({AreaOn(0, 2.0f)}, {}, UnitBounds(), shapes);
  const RunningStats e = Irradiance(lights, Vec3(0.0f), {0, 0, 1}, [](Vec3 p) { return Normalize(p - Vec3(0, 0, 3)); },
                                    200000);
  EXPECT_TRUE(MeanMatches(e, M_PI * 2.0 * 0.64 / 9.0));
}

TEST(ShapeLights, DiskLightGivesItsClosedFormIrradiance) {
  // A disk of radius R facing the receiver on its axis at height h: E = pi L R^2 / (R^2 + h^2).
  Transform down;
  ASSERT_TRUE(Transform::FromMatrix(TranslateMatrix({0, 0, 2}) * RotateMatrix(180.0, {1, 0, 0}) * ScaleMatrix(Vec3(1.5f)), &down));
  const std::vector<AnalyticShape> shapes = {AnalyticShape::Disk(down)};
  const LightSet lights = LightSet::Build({AreaOn(0, 3.0f)}, {}, UnitBounds(), shapes);
  const RunningStats e = Irradiance(lights, Vec3(0.0f), {0, 0, 1}, [](Vec3) { return Vec3(0, 0, -1); }, 200000);
  EXPECT_TRUE(MeanMatches(e, M_PI * 3.0 * 2.25 / (2.25 + 4.0)));
}

TEST(ShapeLights, BadShapeReferencesAreErrors) {
  const std::vector<AnalyticShape> shapes = {AnalyticShape::Sphere({0, 0, 3}, 0.8f)};
  EXPECT_THROW(LightSet::Build({AreaOn(1, 1.0f)}, {}, UnitBounds(), shapes), Error);
  EXPECT_THROW(LightSet::Build({AreaOn(0, 1.0f), AreaOn(0, 1.0f)}, {}, UnitBounds(), shapes), Error);
}

TEST(ShapeLights, TubeLightSamplesAgreeWithTheirDensity) {
  // No closed form handy for a tube: the densities must agree, and the estimate must match a
  // quadrature of the tube's outward surface seen from x.
  const AnalyticShape tube = AnalyticShape::Cylinder({-1, 0, 2}, {1, 0, 2}, 0.3f);
  const std::vector<AnalyticShape> shapes = {tube};
  const LightSet lights = LightSet::Build({AreaOn(0, 1.0f)}, {}, UnitBounds(), shapes);
  const RunningStats e = Irradiance(
      lights, Vec3(0.0f), {0, 0, 1}, [](Vec3 p) { return Normalize(Vec3(0, p.y, p.z - 2)); }, 200000);
  // E = sum over the tube's area of L cos_x cos_l / r^2 where the outward side faces x.
  double quad = 0;
  constexpr int kN = 1000;
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) {
      const ShapeSurface s = tube.SurfaceAt((float(i) + 0.5f) / kN, (float(j) + 0.5f) / kN);
      const Vec3 d = s.p;  // from x = 0 to the point
      const double r2 = Dot(d, d), cos_x = d.z / std::sqrt(r2), cos_l = -Dot(s.n, d) / std::sqrt(r2);
      if (cos_x > 0 && cos_l > 0) quad += cos_x * cos_l / r2;
    }
  }
  quad *= tube.SurfaceArea() / (double(kN) * kN);
  EXPECT_TRUE(MeanMatches(e, quad));
}

TEST(ShapeLights, ASphereLightSeenByTheCameraShowsItsRadiance) {
  TempDir dir;
  WriteFile(dir.File("scene.xml"), R"(<scene>
      <integrator type="path_mis"/>
      <camera type="perspective">
        <transform name="toWorld"><lookat origin="0,0,4" target="0,0,0" up="0,1,0"/></transform>
        <float name="fov" value="60"/><integer name="width" value="8"/><integer name="height" value="8"/>
        <rfilter type="box"/>
      </camera></scene>)");
  Scene scene = LoadScene(dir.File("scene.xml"));
  Bsdf black;
  black.albedo = Vec3(0.0f);
  AddAnalyticShape(&scene, AnalyticShape::Sphere({0, 0, 0}, 1.2f), black);
  scene.emitters.push_back(AreaOn(0, 5.0f));
  // A mesh added after the emitter leaves it on the sphere (it only moves the object index).
  WriteFile(dir.File("far.obj"), "v -1 -1 -50\nv 1 -1 -50\nv 1 1 -50\nf 1 2 3\n");
  Bsdf grey;
  AddMesh(&scene, LoadObj(dir.File("far.obj")), grey);
  scene.BuildAccel();
  EXPECT_TRUE(scene.lights.IsEmissive(1));   // the sphere, after the one mesh
  EXPECT_FALSE(scene.lights.IsEmissive(0));
  RenderOptions options;
  options.spp = 4;
  const RenderResult image = Render(scene, options);
  // The centre pixels lie well inside the sphere's disk in the image.
  for (int y = 3; y <= 4; ++y)
    for (int x = 3; x <= 4; ++x) EXPECT_FLOAT_EQ(image.rgb[3 * (y * 8 + x)], 5.0f) << x << ", " << y;
  EXPECT_EQ(image.rgb[0], 0.0f);  // a corner misses it
}

}  // namespace
}  // namespace lanes
