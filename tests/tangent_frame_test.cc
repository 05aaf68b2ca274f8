// dp/du and dp/dv at a surface point (Scene::Surface) against hand-computed values, as
// Mitsuba 3 defines them for triangles (from the uv deltas, else the axes about ng) and
// spheres, and the shading frame integrators build from them (ShadingFrame): Frame(ns) for
// an isotropic BSDF, Mitsuba's Gram-Schmidt frame for one that NeedsTangentFrame.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "core/transform.h"
#include "render/assembly/instancing.h"
#include "render/assembly/scene.h"
#include "render/integrators/shading_frame.h"

namespace lanes {
namespace {

constexpr double kPiD = 3.14159265358979323846;

void ExpectNear(Vec3 got, Vec3 want, float tol) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
}

Scene OneTriangle(bool uvs) {
  MeshSoA m;
  // p0 = (0,0,0), p1 = (2,0,0), p2 = (0,3,0).
  m.px = {0, 2, 0};
  m.py = {0, 0, 3};
  m.pz = {0, 0, 0};
  m.i0 = {0};
  m.i1 = {1};
  m.i2 = {2};
  if (uvs) {
    // uv0 = (0.1, 0.2), uv1 = (0.1, 0.7), uv2 = (0.4, 0.2): u runs along p2 − p0, v along p1 − p0.
    m.u = {0.1f, 0.1f, 0.4f};
    m.v = {0.2f, 0.7f, 0.2f};
  }
  Scene scene;
  scene.meshes.push_back(std::move(m));
  scene.triangle_offsets = {0, 1};
  return scene;
}

TEST(TangentFrame, TriangleDpDuFromTheUvDeltas) {
  const SurfacePoint s = OneTriangle(true).Surface(0, 0.3f, 0.2f);
  // p1 − p0 = (2,0,0) = 0.5 dp/dv and p2 − p0 = (0,3,0) = 0.3 dp/du.
  ExpectNear(s.dp_du, Vec3(0, 10, 0), 1e-5f);
  ExpectNear(s.dp_dv, Vec3(4, 0, 0), 1e-5f);
}

TEST(TangentFrame, TriangleWithoutUvsUsesTheAxesAboutNg) {
  const SurfacePoint s = OneTriangle(false).Surface(0, 0.3f, 0.2f);
  const Frame axes(s.ng);
  EXPECT_EQ(s.dp_du, axes.s);
  EXPECT_EQ(s.dp_dv, axes.t);
}

TEST(TangentFrame, SphereDpDuFollowsItsParameterisation) {
  Scene scene;
  scene.shapes.push_back(AnalyticShape::Sphere(Vec3(1, 2, 3), 2.0f));
  scene.triangle_offsets = {0};
  // The equator at phi = 0: the point (r, 0, 0) from the centre; dp/du = 2 pi r (0, 1, 0),
  // Mitsuba's dp/dv = pi r (0, 0, -1), negated in lanes' v (1 − Mitsuba's).
  const SurfacePoint s = scene.Surface(0, 0.0f, 0.5f);
  ExpectNear(s.p, Vec3(3, 2, 3), 1e-5f);
  ExpectNear(s.dp_du, Vec3(0, float(4 * kPiD), 0), 1e-4f);
  ExpectNear(s.dp_dv, Vec3(0, 0, float(2 * kPiD)), 1e-4f);
}

TEST(TangentFrame, InstancesCarryTheirObjectsPartialsThroughTheirTransform) {
  // A disk and a sphere placed through an instance, against the same shapes placed directly
  // with the composed transform: the same hit parameters give the same dp/du and dp/dv.
  Transform place, disk_to_group;
  ASSERT_TRUE(Transform::FromMatrix(TranslateMatrix({1, -2, 0.5f}) * RotateMatrix(40, {1, 2, 0.5f}) *
                                        ScaleMatrix({1.5f, 0.7f, 1.1f}),
                                    &place));
  ASSERT_TRUE(Transform::FromMatrix(TranslateMatrix({0, 0, 1.5f}), &disk_to_group));
  Transform similarity;
  ASSERT_TRUE(Transform::FromMatrix(TranslateMatrix({1, -2, 0.5f}) * RotateMatrix(40, {1, 2, 0.5f}) *
                                        ScaleMatrix({1.3f, 1.3f, 1.3f}),
                                    &similarity));
  for (const bool disk : {true, false}) {
    const Transform& to_world = disk ? place : similarity;
    const AnalyticShape shape = disk ? AnalyticShape::Disk(disk_to_group) : AnalyticShape::Sphere(Vec3(0.2f, 0, 0), 0.8f);
    const AnalyticShape direct = disk ? AnalyticShape::Disk(to_world * disk_to_group)
                                      : AnalyticShape::Sphere(Vec3(0.2f, 0, 0), 0.8f, to_world);
    Scene instanced, flat;
    InstanceGroup group;
    group.id = "g";
    AddGroupShape(&group, shape, Bsdf());
    AddInstance(&instanced, AddInstanceGroup(&instanced, std::move(group)), to_world);
    AddAnalyticShape(&flat, direct, Bsdf());
    instanced.BuildAccel();
    flat.BuildAccel();
    const float u = disk ? 0.3f : 0.2f, v = disk ? -0.4f : 0.6f;
    const SurfacePoint a = instanced.Surface(instanced.instance_prims[0], u, v), b = flat.Surface(0, u, v);
    ExpectNear(a.p, b.p, 1e-4f);
    ExpectNear(a.dp_du, b.dp_du, 1e-4f * Length(b.dp_du));
    ExpectNear(a.dp_dv, b.dp_dv, 1e-4f * Length(b.dp_dv));
  }
}

TEST(TangentFrame, OnlyBsdfsThatNeedItGetTheTangentFrame) {
  SurfacePoint sp;
  sp.ns = Normalize(Vec3(0.2f, -0.3f, 0.9f));
  sp.ng = sp.ns;
  sp.dp_du = Vec3(1, 1, 0);
  Bsdf diffuse;
  const Frame plain = ShadingFrame(diffuse, sp), want(sp.ns);
  EXPECT_EQ(std::memcmp(&plain, &want, sizeof plain), 0);
  Bsdf aniso;  // Mitsuba's roughconductor with alpha_u != alpha_v
  aniso.type = BsdfType::kMitsubaRoughConductor;
  aniso.alpha_u = TextureParam(0.1f);
  aniso.alpha_v = TextureParam(0.4f);
  ASSERT_TRUE(aniso.Anisotropic());
  const Frame f = ShadingFrame(aniso, sp);
  EXPECT_EQ(f.n, sp.ns);
  // s is dp/du with its part along n removed, unit length; t completes a right-handed frame.
  const Vec3 s = Normalize(sp.dp_du - sp.ns * Dot(sp.ns, sp.dp_du));
  ExpectNear(f.s, s, 1e-6f);
  ExpectNear(f.t, Cross(sp.ns, s), 1e-6f);
  // dp/du along n leaves no tangent: Frame(ns) instead of NaNs.
  sp.dp_du = sp.ns * 2.0f;
  const Frame fallback = ShadingFrame(aniso, sp);
  EXPECT_EQ(std::memcmp(&fallback, &want, sizeof fallback), 0);
  // BsdfShading hands the differentials to the BSDF only where it needs them.
  EXPECT_EQ(BsdfShading(diffuse, sp).at.surface, nullptr);
  const BsdfShading shading(aniso, sp);
  ASSERT_NE(shading.at.surface, nullptr);
  EXPECT_EQ(shading.at.surface->ng, sp.ng);
}

}  // namespace
}  // namespace lanes
