// An analytic sphere rendered end to end: a diffuse sphere under a point light, each pixel
// wholly on the lit sphere against the closed form L = rho / pi * I * cos(theta) / d^2
// (I = power / 4 pi), pixels wholly off it black; and a sphere in a scene with a mesh, the
// object indices of their hits naming the right BSDF.

#include <gtest/gtest.h>

#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "render/assembly/scene.h"
#include "render/assembly/scene_loader.h"
#include "render/renderer.h"
#include "tests/test_util.h"

namespace lanes {
namespace {

using namespace testing;

constexpr int kSide = 24;

/// Where the ray (o, d) meets the unit sphere at the origin first, if it does.
bool HitUnitSphere(const Ray& r, Vec3* p) {
  const float b = Dot(r.origin, r.direction), c = Dot(r.origin, r.origin) - 1.0f;
  const float a = Dot(r.direction, r.direction);
  const float disc = b * b - a * c;
  if (disc < 0) return false;
  *p = r.origin + r.direction * ((-b - std::sqrt(disc)) / a);
  return true;
}

Scene SphereScene(const TempDir& dir, const std::string& extra) {
  WriteFile(dir.File("scene.xml"), R"(<scene>
      <integrator type="direct_ems"/>
      <camera type="perspective">
        <transform name="toWorld"><lookat origin="0,0,4" target="0,0,0" up="0,1,0"/></transform>
        <float name="fov" value="34"/><integer name="width" value="24"/><integer name="height" value="24"/>
        <rfilter type="box"/>
      </camera>
      <emitter type="point"><point name="position" value="2,1.5,3"/><color name="power" value="40,40,40"/></emitter>
      )" + extra + "</scene>");
  Scene scene = LoadScene(dir.File("scene.xml"));
  Bsdf diffuse;
  diffuse.albedo = Vec3(0.6f);
  AddAnalyticShape(&scene, AnalyticShape::Sphere({0, 0, 0}, 1.0f), diffuse);
  return scene;
}

TEST(ShapeRender, DiffuseSphereUnderAPointLightMatchesTheClosedForm) {
  TempDir dir;
  Scene scene = SphereScene(dir, "");
  tbb::task_arena arena(2);
  RenderResult image;
  arena.execute([&] {
    scene.BuildAccel();
    RenderOptions options;
    options.spp = 64;
    image = Render(scene, options);
  });
  ASSERT_EQ(image.width, kSide);
  const Vec3 light(2, 1.5f, 3);
  const float intensity = 40.0f / (4.0f * kPi);
  int compared = 0, black = 0;
  for (int y = 0; y < kSide; ++y) {
    for (int x = 0; x < kSide; ++x) {
      const float got = image.rgb[3 * (y * kSide + x)];
      int corners_on = 0;
      float min_cos = 1.0f;
      for (const Vec2 c : {Vec2(0, 0), Vec2(1, 0), Vec2(0, 1), Vec2(1, 1)}) {
        Vec3 p;
        if (!HitUnitSphere(scene.camera.GenerateRay(Vec2(float(x) + c.x, float(y) + c.y)), &p)) continue;
        ++corners_on;
        min_cos = std::min(min_cos, Dot(Normalize(p), Normalize(light - p)));
      }
      if (corners_on == 0) {
        EXPECT_EQ(got, 0.0f) << "pixel " << x << ", " << y << " is off the sphere";
        ++black;
        continue;
      }
      // Wholly on the sphere and well inside its lit side: the pixel is the mean of 64
      // uniform samples of the closed form over its square, which quadrature gives, with the
      // spread of those samples for the tolerance (4 standard errors, and float rounding).
      if (corners_on < 4 || min_cos < 0.2f) continue;
      double sum = 0, sum2 = 0;
      constexpr int kQ = 16;
      for (int j = 0; j < kQ; ++j) {
        for (int i = 0; i < kQ; ++i) {
          Vec3 p;
          const Vec2 at(float(x) + (float(i) + 0.5f) / kQ, float(y) + (float(j) + 0.5f) / kQ);
          ASSERT_TRUE(HitUnitSphere(scene.camera.GenerateRay(at), &p));
          const Vec3 to_light = light - p;
          const double d2 = Dot(to_light, to_light);
          const double l = 0.6 / kPi * intensity * Dot(Normalize(p), to_light / float(std::sqrt(d2))) / d2;
          sum += l;
          sum2 += l * l;
        }
      }
      const double want = sum / (kQ * kQ);
      const double sd = std::sqrt(std::max(0.0, sum2 / (kQ * kQ) - want * want));
      EXPECT_NEAR(got, want, 4.0 * sd / 8.0 + 2e-3 * want) << "pixel " << x << ", " << y;
      ++compared;
    }
  }
  EXPECT_GT(compared, 60);
  EXPECT_GT(black, 60);
}

TEST(ShapeRender, ObjectIndicesNameMeshesThenShapes) {
  TempDir dir;
  WriteFile(dir.File("quad.obj"), kQuadObj);
  Scene scene = SphereScene(dir, R"(<mesh type="obj"><string name="filename" value="quad.obj"/>
      <transform name="toWorld"><scale value="3,3,1"/><translate value="0,0,-1"/></transform></mesh>)");
  // A mesh added after the shape still comes first among the objects.
  Bsdf mirror;
  mirror.type = BsdfType::kMirror;
  AddMesh(&scene, MeshSoA(scene.meshes[0]), mirror);
  ASSERT_EQ(scene.bsdfs.size(), 3u);
  EXPECT_EQ(scene.bsdfs[1].type, BsdfType::kMirror);
  EXPECT_EQ(scene.bsdfs[2].albedo.value.x, 0.6f);
  scene.BuildAccel();
  RayBatch rays;
  rays.Resize(2);
  rays.Set(0, {{0, 0, 4}, {0, 0, -1}});      // the sphere first
  rays.Set(1, {{2.5f, 2.5f, 4}, {0, 0, -1}});  // past it, onto the quad
  HitBatch hits;
  scene.accel->Intersect(rays, &hits);
  ASSERT_EQ(hits.prim[0], scene.TriangleCount());  // shape 0 after both meshes' triangles
  const SurfacePoint on_sphere = scene.Surface(hits.prim[0], hits.u[0], hits.v[0]);
  EXPECT_EQ(on_sphere.mesh, 2u);
  EXPECT_NEAR(hits.t[0], 3.0f, 1e-5f);
  EXPECT_NEAR(Length(on_sphere.p - Vec3(0, 0, 1)), 0.0f, 1e-5f);
  EXPECT_NEAR(on_sphere.ng.z, 1.0f, 1e-6f);
  EXPECT_EQ(scene.ShadingNormal(hits.prim[0], hits.u[0], hits.v[0]).z, on_sphere.ns.z);
  ASSERT_LT(hits.prim[1], scene.TriangleCount());
  EXPECT_LT(scene.Surface(hits.prim[1], hits.u[1], hits.v[1]).mesh, 2u);
}

}  // namespace
}  // namespace lanes
