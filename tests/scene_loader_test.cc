// Scene assembly: Nori's defaults, which objects go where, limits, relative paths.
#include <gtest/gtest.h>

#include "core/error.h"
#include "render/integrators/integrator.h"
#include "render/assembly/scene_loader.h"
#include "test_util.h"

namespace lanes {
namespace {

using testing::TempDir;
using testing::WriteFile;

constexpr const char* kCamera = R"(<camera type="perspective"><integer name="width" value="8"/><integer name="height" value="6"/></camera>)";

/// Writes scene.xml (and quad.obj) into dir and loads it.
Scene LoadXml(const TempDir& dir, const std::string& body) {
  WriteFile(dir.File("quad.obj"), testing::kQuadObj);
  WriteFile(dir.File("scene.xml"), "<scene>\n" + body + "\n</scene>\n");
  return LoadScene(dir.File("scene.xml"));
}

std::string LoadXmlError(const TempDir& dir, const std::string& body) {
  return testing::ErrorMessage([&] { LoadXml(dir, body); });
}

TEST(SceneLoader, NoriDefaults) {
  TempDir dir;
  Scene s = LoadXml(dir, R"(<integrator type="normals"/><camera type="perspective"/>)");
  EXPECT_EQ(s.camera.width(), 1280);
  EXPECT_EQ(s.camera.height(), 720);
  EXPECT_FLOAT_EQ(s.camera.perspective().fov(), 30.0f);
  EXPECT_FLOAT_EQ(s.camera.perspective().near_clip(), 1e-4f);
  EXPECT_FLOAT_EQ(s.camera.perspective().far_clip(), 1e4f);
  EXPECT_EQ(s.sampler.sample_count, 1);
  EXPECT_EQ(s.filter.kind(), ReconstructionFilter::Kind::kGaussian);
  EXPECT_FLOAT_EQ(s.filter.radius(), 2.0f);
  EXPECT_STREQ(s.integrator->name(), "normals");
  EXPECT_TRUE(s.meshes.empty());
}

TEST(SceneLoader, FullSceneWithRelativeMeshPath) {
  TempDir dir;
  Scene s = LoadXml(dir, std::string(R"(
    <integrator type="av"><float name="length" value="2.5"/></integrator>
    <sampler type="independent"><integer name="sampleCount" value="7"/></sampler>
    <camera type="perspective"><integer name="width" value="8"/><integer name="height" value="6"/>
      <rfilter type="mitchell"/></camera>
    <mesh type="obj"><string name="filename" value="quad.obj"/>
      <transform name="toWorld"><translate value="0 0 5"/></transform>
      <bsdf type="microfacet"><float name="alpha" value="0.3"/></bsdf>
      <emitter type="area"><color name="radiance" value="1 2 3"/></emitter></mesh>
    <emitter type="point"><point name="position" value="0 0 0"/><color name="power" value="1 1 1"/></emitter>)"));
  EXPECT_EQ(s.sampler.sample_count, 7);
  EXPECT_EQ(s.filter.kind(), ReconstructionFilter::Kind::kMitchell);
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.TriangleCount(), 2u);
  EXPECT_FLOAT_EQ(s.meshes[0].pz[0], 5.0f);
  ASSERT_EQ(s.bsdfs.size(), 1u);
  EXPECT_EQ(s.bsdfs[0].type, BsdfType::kMicrofacet);
  EXPECT_FLOAT_EQ(s.bsdfs[0].alpha, 0.3f);
  ASSERT_EQ(s.emitters.size(), 2u);  // the mesh's area light, then the point light
  EXPECT_EQ(s.emitters[0].type, EmitterType::kArea);
  EXPECT_EQ(s.emitters[0].mesh, 0u);
  EXPECT_FLOAT_EQ(s.emitters[0].radiance.z, 3.0f);
  EXPECT_EQ(s.emitters[1].type, EmitterType::kPoint);
  EXPECT_STREQ(s.integrator->name(), "av");
}

TEST(SceneLoader, PlyMeshWithTransformMatchesTheSameObj) {
  TempDir dir;
  WriteFile(dir.File("quad.ply"),
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
            "-1 -1 0\n1 -1 0\n1 1 0\n-1 1 0\n4 0 1 2 3\n");
  const std::string mesh = R"(<string name="filename" value="quad.X"/>
      <transform name="toWorld"><scale value="2 3 4"/><translate value="0 0 5"/></transform>
      <emitter type="area"><color name="radiance" value="1 1 1"/></emitter></mesh>)";
  auto scene_with = [&](const std::string& type) {
    std::string m = mesh;
    m.replace(m.find("quad.X"), 6, "quad." + type);
    return R"(<integrator type="normals"/>)" + std::string(kCamera) + "<mesh type=\"" + type + "\">" + m;
  };
  const Scene ply = LoadXml(dir, scene_with("ply")), obj = LoadXml(dir, scene_with("obj"));
  ASSERT_EQ(ply.meshes.size(), 1u);
  ASSERT_EQ(ply.TriangleCount(), obj.TriangleCount());
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(ply.meshes[0].px[i], obj.meshes[0].px[i]);
    EXPECT_EQ(ply.meshes[0].py[i], obj.meshes[0].py[i]);
    EXPECT_EQ(ply.meshes[0].pz[i], obj.meshes[0].pz[i]);
  }
  EXPECT_FLOAT_EQ(ply.meshes[0].pz[0], 5.0f);
  ASSERT_EQ(ply.emitters.size(), 1u);
  EXPECT_EQ(ply.emitters[0].mesh, 0u);
}

TEST(SceneLoader, StructuralErrorsNameTheLine) {
  TempDir dir;
  struct Case { std::string body; std::string expect; };
  const std::string integrator = R"(<integrator type="normals"/>)";
  const Case cases[] = {
      {integrator, "no <camera>"},
      {kCamera, "no <integrator>"},
      {integrator + "\n" + kCamera + "\n" + kCamera, "scene.xml:4:1: <scene> takes at most 1 <camera>; the first one is at"},
      {integrator + integrator + kCamera, "at most 1 <integrator>"},
      {integrator + R"(<camera type="orthographic"/>)", "unknown camera type 'orthographic'"},
      {R"(<integrator type="path_tracer"/>)" + std::string(kCamera), "unknown integrator type 'path_tracer'"},
      {integrator + kCamera + R"(<sampler type="halton"/>)", "unknown sampler type"},
      {integrator + kCamera + R"(<bsdf type="diffuse"/>)", "<bsdf> is not allowed inside <scene>"},
      {integrator + R"(<camera type="perspective"><mesh type="obj"/></camera>)", "<mesh> is not allowed inside <camera>"},
      {integrator + kCamera + R"(<mesh type="stl"><string name="filename" value="a.stl"/></mesh>)", "unknown mesh type 'stl' (expected obj or ply)"},
      {integrator + kCamera + R"(<mesh type="ply"><string name="filename" value="nope.ply"/></mesh>)", "nope.ply: cannot open mesh file"},
      {integrator + kCamera + R"(<mesh type="obj"/>)", "missing required property 'filename'"},
      {integrator + kCamera + R"(<mesh type="obj"><string name="filename" value="nope.obj"/></mesh>)", "nope.obj: cannot open mesh file"},
      {integrator + kCamera + R"(<mesh type="obj"><string name="filename" value="quad.obj"/><bsdf type="diffuse"/><bsdf type="mirror"/></mesh>)", "at most 1 <bsdf>"},
      {integrator + kCamera + R"(<mesh type="obj"><string name="filename" value="quad.obj"/><bsdf type="plastic"/></mesh>)", "unknown bsdf type 'plastic'"},
      {integrator + kCamera + R"(<mesh type="obj"><string name="filename" value="quad.obj"/><emitter type="point"/></mesh>)", "area (the only emitter"},
      {integrator + kCamera + R"(<emitter type="area"/>)", "must be inside the <mesh>"},
      {integrator + R"(<camera type="perspective"><integer name="width" value="0"/></camera>)", "'width' must be between 1 and"},
      {integrator + R"(<camera type="perspective"><integer name="height" value="-5"/></camera>)", "'height' must be between 1 and"},
      {integrator + R"(<camera type="perspective"><integer name="width" value="30000"/><integer name="height" value="30000"/></camera>)", "too large"},
      {integrator + R"(<camera type="perspective"><float name="fov" value="180"/></camera>)", "'fov' must be in (0, 180)"},
      {integrator + R"(<camera type="perspective"><float name="nearClip" value="0"/></camera>)", "nearClip < farClip"},
      {integrator + R"(<camera type="perspective"><transform name="toWorld"><scale value="0 1 1"/></transform></camera>)", "not invertible"},
      {integrator + kCamera + R"(<sampler type="independent"><integer name="sampleCount" value="0"/></sampler>)", "'sampleCount' must be between 1 and"},
      {integrator + kCamera + R"(<sampler type="independent"><integer name="sampleCount" value="2000000000"/></sampler>)", "'sampleCount' must be between 1 and"},
      {integrator + R"(<camera type="perspective"><rfilter type="catmullrom"/></camera>)", "unknown rfilter type"},
      {integrator + R"(<camera type="perspective"><rfilter type="gaussian"><float name="radius" value="40"/></rfilter></camera>)", "'radius' must be in"},
      {R"(<integrator type="simple"/>)" + std::string(kCamera), "missing required property 'position'"},
      {R"(<integrator type="av"><float name="length" value="-1"/></integrator>)" + std::string(kCamera), "must be positive"},
      {R"(<integrator type="normals"><integer name="length" value="1"/></integrator>)" + std::string(kCamera), ""},
  };
  for (const Case& c : cases) {
    const std::string message = LoadXmlError(dir, c.body);
    if (c.expect.empty()) {
      EXPECT_EQ(message, "") << c.body;
      continue;
    }
    EXPECT_NE(message.find("scene.xml"), std::string::npos) << c.body << " -> " << message;
    EXPECT_NE(message.find(c.expect), std::string::npos) << c.body << " -> " << message;
  }
}

TEST(SceneLoader, TestRootIsReportedAsUnsupported) {
  TempDir dir;
  WriteFile(dir.File("t.xml"), R"(<test type="ttest"><scene/></test>)");
  try {
    LoadScene(dir.File("t.xml"));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not supported"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lanes
