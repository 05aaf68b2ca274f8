// Instancing (a two-level BVH): a group traced through instance transforms answers as the
// same geometry flattened into world space does, closest and any hit, renders the same, and
// keeps one copy of the group's geometry however many instances place it.

#include <gtest/gtest.h>

#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "geometry/mesh_finish.h"
#include "geometry/primitive_meshes.h"
#include "render/assembly/instancing.h"
#include "render/assembly/scene.h"
#include "render/assembly/scene_loader.h"
#include "render/renderer.h"
#include "tests/mitsuba_test_util.h"
#include "tests/test_util.h"

namespace lanes {
namespace {

using namespace testing;

Transform Of(const Matrix4& m) {
  Transform t;
  EXPECT_TRUE(Transform::FromMatrix(m, &t));
  return t;
}

/// Instance transforms: a translation, a rotation with non-uniform scale, and a mirroring one.
std::vector<Transform> InstanceTransforms() {
  return {Of(TranslateMatrix({2.5f, 0, 0})),
          Of(TranslateMatrix({-2, 1, 0.5f}) * RotateMatrix(37, {1, 2, 0.5f}) * ScaleMatrix({1.5f, 0.6f, 1.1f})),
          Of(TranslateMatrix({0, -2.2f, -1}) * RotateMatrix(-70, {0.3f, 0, 1}) * ScaleMatrix({-0.8f, 1.3f, 0.9f}))};
}

/// The group: a unit cube and a disk beside it, in the group's space.
InstanceGroup TestGroup() {
  const Transform disk_to_group = Of(TranslateMatrix({0, 0, 1.5f}) * ScaleMatrix({0.7f, 0.7f, 1}));
  InstanceGroup group;
  group.id = "g";
  Bsdf white, red;
  white.albedo = Vec3(0.7f);
  red.albedo = Vec3(0.7f, 0.2f, 0.2f);
  AddGroupShape(&group, AnalyticShape::Disk(disk_to_group), red);  // before the mesh: meshes still first
  AddGroupMesh(&group, CubeMesh(Transform()), white);
  return group;
}

/// The instanced scene, or (flatten) the same geometry as plain world-space objects: object
/// i is instance i's cube, object 3 + i its disk.
void AddGeometry(Scene* scene, bool flatten) {
  const std::vector<Transform> placements = InstanceTransforms();
  const InstanceGroup group = TestGroup();
  if (!flatten) {
    const uint32_t g = AddInstanceGroup(scene, group);
    for (const Transform& t : placements) AddInstance(scene, g, t);
    return;
  }
  for (const Transform& t : placements) {
    // Through the steps every loaded mesh ends with (not CubeMesh(t), which rewinds its
    // faces under a mirroring transform).
    MeshSoA cube = group.meshes[0];
    FinishMesh(t, &cube);
    AddMesh(scene, std::move(cube), group.bsdfs[0]);
    AddAnalyticShape(scene, AnalyticShape::Disk(t * group.shapes[0].to_world), group.bsdfs[1]);
  }
}

RayBatch RandomRays(int n, uint64_t seed) {
  Pcg32 rng(seed, 7);
  auto uniform = [&](float lo, float hi) { return lo + (hi - lo) * rng.NextFloat(); };
  RayBatch rays;
  rays.Resize(n);
  for (int i = 0; i < n; ++i) {
    const Vec3 o(uniform(-6, 6), uniform(-6, 6), uniform(-6, 6));
    const Vec3 target(uniform(-3, 3), uniform(-3, 3), uniform(-2, 2));
    // Not unit length: t must still mean the same point in both scenes.
    const Vec3 d = (target - o) * uniform(0.3f, 2.0f);
    rays.Set(i, {o, d, 0.0f, i % 5 == 0 ? uniform(0.2f, 1.0f) : std::numeric_limits<float>::infinity()});
  }
  return rays;
}

TEST(Instancing, HitsMatchTheFlattenedGeometry) {
  Scene instanced, flat;
  AddGeometry(&instanced, false);
  AddGeometry(&flat, true);
  instanced.BuildAccel();
  flat.BuildAccel();
  ASSERT_EQ(instanced.instance_prims.size(), 4u);
  const RayBatch rays = RandomRays(4000, 11);
  for (const TraceKernel kernel : {TraceKernel::kAuto, TraceKernel::kSingle, TraceKernel::kPacket8}) {
    HitBatch a, b;
    instanced.accel->Intersect(rays, &a, kernel);
    flat.accel->Intersect(rays, &b, kernel);
    std::vector<uint8_t> oa, ob;
    instanced.accel->Occluded(rays, &oa, kernel);
    flat.accel->Occluded(rays, &ob, kernel);
    int hits = 0, mismatched = 0, occluded_mismatched = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
      occluded_mismatched += oa[i] != ob[i];
      const bool ha = a.prim[i] != kInvalidPrim, hb = b.prim[i] != kInvalidPrim;
      if (ha != hb) {
        ++mismatched;
        continue;
      }
      if (!ha) continue;
      ++hits;
      const SurfacePoint sa = instanced.Surface(a.prim[i], a.u[i], a.v[i]);
      const SurfacePoint sb = flat.Surface(b.prim[i], b.u[i], b.v[i]);
      // Flattened object 2i+... : mesh i is instance i's cube, shape i (object 3 + i) its disk.
      const uint32_t instance = uint32_t(std::upper_bound(instanced.instance_prims.begin(),
                                                          instanced.instance_prims.end(), a.prim[i]) -
                                         instanced.instance_prims.begin()) - 1;
      const bool a_disk = sa.mesh == instanced.groups[0].first_object + 1;
      const uint32_t want = a_disk ? 3 + instance : instance;
      if (sb.mesh != want || std::fabs(a.t[i] - b.t[i]) > 1e-4f * b.t[i]) {
        ++mismatched;
        continue;
      }
      EXPECT_LT(Length(sa.p - sb.p), 1e-4f * (1 + Length(sb.p))) << i;
      EXPECT_GT(Dot(sa.ng, sb.ng), 0.9999f) << i << " instance " << instance << " disk " << a_disk;
      EXPECT_GT(Dot(sa.ns, sb.ns), 0.999f) << i;
      EXPECT_EQ(instanced.ShadingNormal(a.prim[i], a.u[i], a.v[i]).x, sa.ns.x);
      EXPECT_EQ(instanced.bsdfs[sa.mesh].albedo.value.y, flat.bsdfs[sb.mesh].albedo.value.y);
    }
    EXPECT_GT(hits, 800);
    // Rounding may move a hit across an edge; nothing more.
    EXPECT_LE(mismatched, 4) << TraceKernelName(kernel);
    EXPECT_LE(occluded_mismatched, 4) << TraceKernelName(kernel);
  }
}

TEST(Instancing, KeepsOneCopyOfTheGroup) {
  Scene scene;
  AddGeometry(&scene, false);
  scene.BuildAccel();
  scene.BuildAccel();  // a rebuild numbers the same objects again
  ASSERT_EQ(scene.groups.size(), 1u);
  EXPECT_EQ(scene.groups[0].meshes.size(), 1u);
  EXPECT_EQ(scene.instances.size(), 3u);
  EXPECT_TRUE(scene.meshes.empty());
  EXPECT_EQ(scene.bsdfs.size(), 2u);  // the group's, once
  EXPECT_EQ(scene.groups[0].first_object, 0u);
  EXPECT_EQ(scene.accel->stats().triangles, 0u);
  EXPECT_EQ(scene.instance_prims.back(), 3 * scene.groups[0].PrimCount());
}

TEST(Instancing, RejectsBadTransformsAndGroups) {
  Scene scene;
  AddInstanceGroup(&scene, TestGroup());
  Matrix4 singular = ScaleMatrix({1, 0, 1});
  Transform t;
  EXPECT_FALSE(Transform::FromMatrix(singular, &t));
  Matrix4 projective;
  projective(3, 2) = 0.5;
  EXPECT_THROW(AddInstance(&scene, 0, Of(projective)), Error);
  EXPECT_THROW(AddInstance(&scene, 1, Transform()), Error);
}

RenderResult RenderIt(const TempDir& dir, bool flatten) {
  WriteFile(dir.File("scene.xml"), R"(<scene>
      <integrator type="path_mis"/>
      <sampler type="independent"><integer name="sampleCount" value="4"/></sampler>
      <camera type="perspective">
        <transform name="toWorld"><lookat origin="1,2,9" target="0,0,0" up="0,1,0"/></transform>
        <float name="fov" value="50"/><integer name="width" value="24"/><integer name="height" value="24"/>
      </camera>
      <emitter type="point"><point name="position" value="3,5,6"/><color name="power" value="900,900,900"/></emitter>
      </scene>)");
  Scene scene = LoadScene(dir.File("scene.xml"));
  AddGeometry(&scene, flatten);
  tbb::task_arena arena(2);
  RenderResult image;
  arena.execute([&] {
    scene.BuildAccel();
    RenderOptions options;
    options.spp = 4;
    image = Render(scene, options);
  });
  return image;
}

TEST(Instancing, RendersAsTheFlattenedScene) {
  TempDir dir;
  const RenderResult a = RenderIt(dir, false);
  const RenderResult b = RenderIt(dir, true);
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  double diff = 0, total = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    diff += std::fabs(double(a.rgb[i]) - b.rgb[i]);
    total += b.rgb[i];
  }
  EXPECT_GT(total, 0.0);
  // The same samples see the same geometry up to rounding: only a few edge paths differ.
  EXPECT_LT(diff, 0.02 * total);
}

/// A Mitsuba scene with a default sensor.
Scene LoadWithSensor(const TempDir& dir, const std::string& body) {
  return testing::LoadMitsuba(dir, "<sensor type=\"perspective\"/>\n" + body);
}

constexpr const char* kGroup = R"(<shape type="shapegroup" id="g">
  <shape type="cube"><bsdf type="diffuse"><rgb name="reflectance" value="0.1,0.2,0.3"/></bsdf></shape>
  <shape type="sphere"><float name="radius" value="0.5"/></shape>
</shape>)";

std::string InstanceAt(const std::string& translate) {
  return R"(<shape type="instance"><ref id="g"/><transform name="to_world"><translate value=")" + translate +
         R"("/></transform></shape>)";
}

TEST(Instancing, MitsubaShapegroupsBuildOnceAndPlaceEachInstance) {
  TempDir dir;
  Scene scene = LoadWithSensor(dir, std::string(kGroup) + InstanceAt("3,0,0") + InstanceAt("-3,0,0") + InstanceAt("0,5,0"));
  ASSERT_EQ(scene.groups.size(), 1u);
  EXPECT_EQ(scene.groups[0].meshes.size(), 1u);
  EXPECT_EQ(scene.groups[0].shapes.size(), 1u);
  EXPECT_TRUE(scene.meshes.empty());
  ASSERT_EQ(scene.instances.size(), 3u);
  scene.BuildAccel();
  RayBatch rays;
  rays.Resize(2);
  rays.Set(0, {{-3, 0, 10}, {0, 0, -1}});  // the second instance's cube, at z = 1
  rays.Set(1, {{0, 0, 10}, {0, 0, -1}});   // between the instances
  HitBatch hits;
  scene.accel->Intersect(rays, &hits);
  ASSERT_NE(hits.prim[0], kInvalidPrim);
  EXPECT_NEAR(hits.t[0], 9.0f, 1e-5f);
  const SurfacePoint s = scene.Surface(hits.prim[0], hits.u[0], hits.v[0]);
  EXPECT_NEAR(s.p.x, -3.0f, 1e-5f);
  EXPECT_NEAR(scene.bsdfs[s.mesh].albedo.value.z, 0.3f, 1e-6f);
  EXPECT_EQ(hits.prim[1], kInvalidPrim);
}

TEST(Instancing, MitsubaInstancingErrorsNameTheirLine) {
  TempDir dir;
  EXPECT_NE(ErrorMessage([&] {
              LoadWithSensor(dir, R"(<shape type="shapegroup" id="g">
  <shape type="shapegroup" id="h"><shape type="cube"/></shape></shape>)");
            }).find("m.xml:4"),
            std::string::npos);
  EXPECT_NE(ErrorMessage([&] { LoadWithSensor(dir, R"(<shape type="instance"/>)"); }).find("needs a <ref> to a shapegroup"),
            std::string::npos);
  EXPECT_NE(ErrorMessage([&] {
              LoadWithSensor(dir, R"(<shape type="cube" id="c"/>
<shape type="instance"><ref id="c"/></shape>)");
            }).find("m.xml:4"),
            std::string::npos);
  const std::string unknown = ErrorMessage([&] {
    LoadWithSensor(dir, std::string(kGroup) + R"(<shape type="instance"><ref id="g"/>
<float name="scale" value="2"/></shape>)");
  });
  EXPECT_NE(unknown.find("m.xml:7"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("'scale'"), std::string::npos) << unknown;
  const std::string emitter = ErrorMessage([&] {
    LoadWithSensor(dir, R"(<shape type="shapegroup" id="g">
  <shape type="cube"><emitter type="area"><rgb name="radiance" value="1"/></emitter></shape></shape>)");
  });
  EXPECT_NE(emitter.find("cannot carry an emitter"), std::string::npos) << emitter;
}

}  // namespace
}  // namespace lanes
