// LoadBsdf: Nori's defaults, every valid property read, and errors at file:line:column.
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/log.h"
#include "render/materials/bsdf.h"
#include "scene/scene_node.h"
#include "scene/xml_reader.h"

namespace lanes {
namespace {

std::unique_ptr<SceneNode> Parse(const std::string& bsdf) {
  return ParseSceneText("<scene>\n" + bsdf + "\n</scene>", "dir/scene.xml");
}

Bsdf Load(const std::string& bsdf) {
  auto root = Parse(bsdf);
  return LoadBsdf(*root->children[0]);
}

TEST(BsdfLoader, NoriDefaults) {
  const Bsdf d = Load(R"(<bsdf type="diffuse"/>)");
  EXPECT_EQ(d.type, BsdfType::kDiffuse);
  EXPECT_EQ(d.albedo.value, Vec3(0.5f));
  EXPECT_FALSE(d.albedo.texture);
  EXPECT_EQ(Load(R"(<bsdf type="mirror"/>)").type, BsdfType::kMirror);
  const Bsdf g = Load(R"(<bsdf type="dielectric"/>)");
  EXPECT_EQ(g.type, BsdfType::kDielectric);
  EXPECT_FLOAT_EQ(g.int_ior, 1.5046f);
  EXPECT_FLOAT_EQ(g.ext_ior, 1.000277f);
  const Bsdf m = Load(R"(<bsdf type="microfacet"/>)");
  EXPECT_EQ(m.type, BsdfType::kMicrofacet);
  EXPECT_FLOAT_EQ(m.alpha, 0.1f);
  EXPECT_EQ(m.kd, Vec3(0.5f));
  EXPECT_FLOAT_EQ(m.int_ior, 1.5046f);
  const Bsdf c = Load(R"(<bsdf type="roughconductor"/>)");
  EXPECT_EQ(c.type, BsdfType::kRoughConductor);
  EXPECT_FLOAT_EQ(c.alpha, 0.1f);
  EXPECT_EQ(c.eta, Bsdf{}.eta);
  EXPECT_EQ(c.k, Bsdf{}.k);
}

TEST(BsdfLoader, ReadsEveryValidProperty) {
  const char* files[] = {
      R"(<bsdf type="diffuse"><color name="albedo" value="0.1 0.2 0.3"/></bsdf>)",
      R"(<bsdf type="dielectric"><float name="intIOR" value="1.33"/><float name="extIOR" value="1.1"/></bsdf>)",
      R"(<bsdf type="microfacet"><float name="alpha" value="0.3"/><float name="intIOR" value="1.7"/>
         <float name="extIOR" value="1.2"/><color name="kd" value="0.2 0.1 0.6"/></bsdf>)",
      R"(<bsdf type="roughconductor"><float name="alpha" value="0.25"/><color name="eta" value="0.14 0.37 1.44"/>
         <color name="k" value="4.4 2.4 1.6"/></bsdf>)",
  };
  for (const char* f : files) {
    auto root = Parse(f);
    const Bsdf b = LoadBsdf(*root->children[0]);
    // The scene assembler warns about whatever the loader left unread: nothing may be left.
    EXPECT_TRUE(root->children[0]->properties.UnreadNames().empty()) << f;
    (void)b;
  }
  const Bsdf m = Load(files[2]);
  EXPECT_FLOAT_EQ(m.alpha, 0.3f);
  EXPECT_FLOAT_EQ(m.int_ior, 1.7f);
  EXPECT_FLOAT_EQ(m.ext_ior, 1.2f);
  EXPECT_EQ(m.kd, Vec3(0.2f, 0.1f, 0.6f));
  const Bsdf c = Load(files[3]);
  EXPECT_EQ(c.eta, Vec3(0.14f, 0.37f, 1.44f));
  EXPECT_EQ(c.k, Vec3(4.4f, 2.4f, 1.6f));
  // An integer alpha is a number like any other.
  EXPECT_FLOAT_EQ(Load(R"(<bsdf type="microfacet"><integer name="alpha" value="1"/></bsdf>)").alpha, 1.0f);
}

void ExpectError(const std::string& bsdf, const std::string& where, const std::string& what) {
  try {
    Load(bsdf);
    ADD_FAILURE() << "expected an error for " << bsdf;
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("dir/scene.xml:" + where, 0), 0u) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  }
}

TEST(BsdfLoader, ErrorsNameFileLineAndColumn) {
  ExpectError(R"(<bsdf type="lambert"/>)", "2:1:",
              "unknown bsdf type 'lambert' (expected diffuse, mirror, dielectric, microfacet or roughconductor)");
  ExpectError("<bsdf type=\"diffuse\">\n  <color name=\"albedo\" value=\"0.5 -0.1 0.5\"/>\n</bsdf>", "3:3:",
              "'albedo' must have finite components >= 0");
  ExpectError("<bsdf type=\"dielectric\">\n<float name=\"intIOR\" value=\"0\"/></bsdf>", "3:1:",
              "'intIOR' must be a positive index of refraction");
  ExpectError("<bsdf type=\"microfacet\">\n<float name=\"extIOR\" value=\"-1.5\"/></bsdf>", "3:1:", "'extIOR'");
  ExpectError("<bsdf type=\"microfacet\">\n<float name=\"alpha\" value=\"0\"/></bsdf>", "3:1:",
              "'alpha' must be in (0, 4], got 0 (for a perfectly smooth surface use mirror or dielectric)");
  ExpectError("<bsdf type=\"roughconductor\">\n<float name=\"alpha\" value=\"5\"/></bsdf>", "3:1:", "'alpha' must be in (0, 4]");
  ExpectError("<bsdf type=\"microfacet\">\n<color name=\"kd\" value=\"0.5 1.2 0.5\"/></bsdf>", "3:1:",
              "specular weight 1 - max(kd) would be negative");
  ExpectError("<bsdf type=\"roughconductor\">\n<color name=\"eta\" value=\"0.2 0 1\"/></bsdf>", "3:1:", "'eta' must have components > 0");
  ExpectError("<bsdf type=\"roughconductor\">\n<color name=\"k\" value=\"1 -2 1\"/></bsdf>", "3:1:", "'k'");
  ExpectError("<bsdf type=\"dielectric\">\n<color name=\"intIOR\" value=\"1 1 1\"/></bsdf>", "3:1:", "intIOR");
  ExpectError("<bsdf type=\"diffuse\">\n  <bsdf type=\"mirror\"/></bsdf>", "3:3:", "cannot contain <bsdf>");
}

TEST(BsdfLoader, AlbedoAboveOneWarnsButLoads) {
  const int before = WarningCount();
  const Bsdf b = Load(R"(<bsdf type="diffuse"><color name="albedo" value="1.2 0.5 0.5"/></bsdf>)");
  EXPECT_EQ(b.albedo.value, Vec3(1.2f, 0.5f, 0.5f));
  EXPECT_EQ(WarningCount(), before + 1);
}

}  // namespace
}  // namespace lanes
