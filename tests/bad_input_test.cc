// Every class of bad input, end to end through the lanes binary, as a table: each case must
// exit non-zero with the exit status for its class, name the file (and line, where the input
// has lines) in its message, and leave no image, partial image or temporary behind.
// New scene features add their own broken inputs here.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "test_util.h"

namespace lanes {
namespace {

using testing::RunLanesBinary;
using testing::TempDir;
using testing::WriteFile;

struct BadInput {
  const char* name;
  /// scene.xml's text (lines matter: expectations name them); empty for none.
  std::string scene;
  /// Further files in the scene's directory.
  std::map<std::string, std::string> files;
  /// Arguments after the binary; {dir} is the case's directory. Empty: render the scene.
  std::string arguments;
  /// Substrings the output must contain, {dir} replaced: where the problem is, and what.
  std::vector<std::string> expect;
  int status = 1;
  /// Environment assignments for the run (e.g. a lower memory budget).
  std::string env = "";
};

const char* const kCamera = R"(  <camera type="perspective">
    <integer name="width" value="8"/><integer name="height" value="6"/>
  </camera>
)";
const char* const kMesh = R"(  <mesh type="obj"><string name="filename" value="quad.obj"/></mesh>
)";

std::string Scene(const std::string& body) { return "<scene>\n  <integrator type=\"ao\"/>\n" + body + "</scene>\n"; }

std::string WithMesh(const std::string& file) {
  return Scene(std::string(kCamera) + "  <mesh type=\"obj\"><string name=\"filename\" value=\"" + file +
               "\"/></mesh>\n");
}

/// A scene whose one mesh (quad.obj) holds `inner` on line 7.
std::string MeshWith(const std::string& inner) {
  return Scene(std::string(kCamera) + "  <mesh type=\"obj\"><string name=\"filename\" value=\"quad.obj\"/>\n    " +
               inner + "\n  </mesh>\n");
}

/// A scene whose integrator (line 2) is `integrator`, with a camera and quad.obj.
std::string WithIntegrator(const std::string& integrator) {
  return "<scene>\n  " + integrator + "\n" + std::string(kCamera) + kMesh + "</scene>\n";
}

std::vector<uint8_t> RayHeader(uint32_t count) {
  std::vector<uint8_t> h = {'R', 'A', 'Y', 'S', 1, 0, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 4; ++i) h.push_back(uint8_t(count >> (8 * i)));
  h.resize(32, 0);
  return h;
}

std::string Bytes(const std::vector<uint8_t>& b) { return std::string(b.begin(), b.end()); }

std::vector<BadInput> Cases() {
  std::string big_obj;
  for (int i = 0; i < 20000; ++i) big_obj += "v " + std::to_string(i) + " 0 " + std::to_string(i % 7) + "\n";
  for (int i = 1; i + 2 <= 20000; ++i) big_obj += "f " + std::to_string(i) + " " + std::to_string(i + 1) + " " + std::to_string(i + 2) + "\n";
  const std::string rays_truncated = Bytes(RayHeader(4)) + std::string(3 * 32 + 5, '\0');
  std::string rays_lying_count = Bytes(RayHeader(0xFFFFFFF0u));
  return {
      // Scene files: syntax.
      {"malformed_xml", "<scene>\n  <integrator type=\"ao\">\n</scene>\n", {}, {}, {"scene.xml:3:"}},
      {"empty_scene_file", "", {}, {}, {"scene.xml", "empty"}},
      {"not_xml", std::string("\x89PNG\r\n\x1a\n\0\0\0", 11), {}, {}, {"scene.xml:3:", "NUL"}},
      {"unknown_tag", Scene(std::string(kCamera) + "  <sphere radius=\"1\"/>\n"), {}, {}, {"scene.xml:6:", "sphere"}},
      {"unknown_attribute", Scene("  <camera type=\"perspective\" fov=\"3\"/>\n"), {}, {}, {"scene.xml:3:", "fov"}},
      {"unparsable_integer", Scene("  <camera type=\"perspective\">\n    <integer name=\"width\" value=\"wide\"/>\n  </camera>\n"),
       {}, {}, {"scene.xml:4:", "wide"}},
      {"wrong_property_type", Scene("  <camera type=\"perspective\">\n    <float name=\"width\" value=\"8\"/>\n  </camera>\n"),
       {}, {}, {"scene.xml:4:", "width"}},
      {"nan_float", Scene("  <camera type=\"perspective\">\n    <float name=\"fov\" value=\"nan\"/>\n  </camera>\n"),
       {}, {}, {"scene.xml:4:"}},
      {"singular_transform", Scene("  <camera type=\"perspective\">\n    <transform name=\"toWorld\">\n      <scale value=\"0, 1, 1\"/>\n    </transform>\n  </camera>\n"),
       {}, {}, {"scene.xml:4:", "invertible"}},
      {"duplicate_camera", Scene(std::string(kCamera) + kCamera + kMesh), {}, {}, {"scene.xml:6:", "at most 1"}},
      {"unknown_integrator", "<scene>\n  <integrator type=\"magic\"/>\n" + std::string(kCamera) + "</scene>\n", {}, {},
       {"scene.xml:2:", "magic"}},
      {"root_not_scene", "<mesh type=\"obj\"/>\n", {}, {}, {"scene.xml:1:"}},
      // Sizes that cannot be rendered or cannot fit.
      {"image_side_too_large", Scene("  <camera type=\"perspective\">\n    <integer name=\"width\" value=\"1000000\"/>\n  </camera>\n"),
       {}, {}, {"scene.xml:4:", "width"}},
      {"image_too_many_pixels", Scene("  <camera type=\"perspective\">\n    <integer name=\"width\" value=\"32768\"/>\n    <integer name=\"height\" value=\"32768\"/>\n  </camera>\n"),
       {}, {}, {"scene.xml:3:", "too large"}},
      {"image_over_memory_budget", Scene("  <camera type=\"perspective\">\n    <integer name=\"width\" value=\"4096\"/>\n    <integer name=\"height\" value=\"4096\"/>\n  </camera>\n" + std::string(kMesh)),
       {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:3:", "memory"}, 1, "LANES_MEMORY_LIMIT=256M"},
      {"sample_count_too_large", Scene(std::string(kCamera) + "  <sampler type=\"independent\">\n    <integer name=\"sampleCount\" value=\"100000000\"/>\n  </sampler>\n"),
       {}, {}, {"scene.xml:7:", "sampleCount"}},
      {"integer_overflow", Scene("  <camera type=\"perspective\">\n    <integer name=\"width\" value=\"99999999999999999999\"/>\n  </camera>\n"),
       {}, {}, {"scene.xml:4:"}},
      // Meshes.
      {"missing_mesh", WithMesh("missing.obj"), {}, {}, {"missing.obj", "scene.xml:6:"}},
      {"mesh_is_a_directory", WithMesh("dir.obj"), {{"dir.obj/x", "y"}}, {}, {"dir.obj", "scene.xml:6:"}},
      {"mesh_is_a_fifo", WithMesh("pipe.obj"), {{"pipe.obj", "<fifo>"}}, {}, {"pipe.obj", "regular file"}},
      {"nan_in_obj", WithMesh("nan.obj"), {{"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"}}, {}, {"nan.obj:2:"}},
      {"inf_in_obj", WithMesh("inf.obj"), {{"inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1e39 0\nf 1 2 3\n"}}, {}, {"inf.obj:3:"}},
      {"missing_coordinate", WithMesh("short.obj"), {{"short.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n"}}, {}, {"short.obj:2:"}},
      {"index_out_of_range", WithMesh("range.obj"), {{"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"}}, {}, {"range.obj:4:", "does not exist"}},
      {"index_zero", WithMesh("zero.obj"), {{"zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"}}, {}, {"zero.obj:4:"}},
      {"relative_index_before_start", WithMesh("rel.obj"), {{"rel.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf -1 -2 -9\n"}}, {}, {"rel.obj:5:", "does not exist"}},
      {"coordinates_too_large", WithMesh("far.obj"), {{"far.obj", "v 0 0 0\nv 1e20 0 0\nv 0 1e20 0\nf 1 2 3\n"}}, {}, {"far.obj", "1e12"}},
      {"only_degenerate_faces", WithMesh("flat.obj"), {{"flat.obj", "v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n"}}, {}, {"flat.obj", "zero-area"}},
      {"binary_obj", WithMesh("bin.obj"), {{"bin.obj", std::string("v 0 0 0\n\0\0\x01\x02", 12)}}, {}, {"bin.obj", "NUL"}},
      {"mesh_over_memory_budget", WithMesh("big.obj"), {{"big.obj", big_obj}}, {}, {"big.obj", "memory"}, 1, "LANES_MEMORY_LIMIT=1M"},
      {"bad_memory_limit", WithMesh("quad.obj"), {{"quad.obj", testing::kQuadObj}}, {}, {"LANES_MEMORY_LIMIT", "lots"}, 1,
       "LANES_MEMORY_LIMIT=lots"},
      // BSDFs and textures.
      {"unknown_bsdf", MeshWith("<bsdf type=\"plastic\"/>"), {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:7:", "plastic"}},
      {"negative_albedo", MeshWith("<bsdf type=\"diffuse\"><color name=\"albedo\" value=\"0.5,-1,0.5\"/></bsdf>"),
       {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:7:", "albedo"}},
      {"zero_ior", MeshWith("<bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"0\"/></bsdf>"),
       {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:7:", "intIOR"}},
      {"zero_roughness", MeshWith("<bsdf type=\"microfacet\"><float name=\"alpha\" value=\"0\"/></bsdf>"),
       {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:7:", "alpha"}},
      {"kd_above_one", MeshWith("<bsdf type=\"microfacet\"><color name=\"kd\" value=\"1.5,0,0\"/></bsdf>"),
       {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:7:", "kd"}},
      {"missing_texture", MeshWith("<bsdf type=\"diffuse\"><texture type=\"bitmap\" name=\"albedo\"><string name=\"filename\" value=\"wood.png\"/></texture></bsdf>"),
       {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:7:", "wood.png"}},
      {"texture_not_an_image", MeshWith("<bsdf type=\"diffuse\"><texture type=\"bitmap\" name=\"albedo\"><string name=\"filename\" value=\"wood.png\"/></texture></bsdf>"),
       {{"quad.obj", testing::kQuadObj}, {"wood.png", "not a png"}}, {}, {"scene.xml:7:", "wood.png"}},
      // Emitters.
      {"negative_radiance", MeshWith("<emitter type=\"area\"><color name=\"radiance\" value=\"1,-2,1\"/></emitter>"),
       {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:7:", "radiance"}},
      {"point_light_without_power", Scene(std::string(kCamera) + kMesh + "  <emitter type=\"point\"><point name=\"position\" value=\"0,0,1\"/></emitter>\n"),
       {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:7:", "power"}},
      {"cone_wider_than_the_sphere", Scene(std::string(kCamera) + kMesh + "  <emitter type=\"distantdisk\"><color name=\"radiance\" value=\"1,1,1\"/><float name=\"thetaA\" value=\"200\"/></emitter>\n"),
       {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:7:", "thetaA"}},
      {"missing_envmap", Scene(std::string(kCamera) + kMesh + "  <emitter type=\"envmap\"><string name=\"filename\" value=\"sky.exr\"/></emitter>\n"),
       {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:7:", "sky.exr"}},
      {"scaled_envmap_frame", Scene(std::string(kCamera) + kMesh + "  <emitter type=\"envmap\"><string name=\"filename\" value=\"sky.exr\"/><transform name=\"toWorld\"><scale value=\"2,2,2\"/></transform></emitter>\n"),
       {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:7:", "toWorld"}},
      {"area_light_outside_a_mesh", Scene(std::string(kCamera) + kMesh + "  <emitter type=\"area\"><color name=\"radiance\" value=\"1,1,1\"/></emitter>\n"),
       {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:7:", "inside the <mesh>"}},
      // Integrators and statistical tests.
      {"zero_max_depth", WithIntegrator("<integrator type=\"path_mis\"><integer name=\"maxDepth\" value=\"0\"/></integrator>"),
       {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:2:", "maxDepth"}},
      {"negative_photon_count", WithIntegrator("<integrator type=\"photonmapper\"><integer name=\"photonCount\" value=\"-1\"/></integrator>"),
       {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:2:", "photonCount"}},
      {"negative_photon_radius", WithIntegrator("<integrator type=\"photonmapper\"><float name=\"photonRadius\" value=\"-0.5\"/></integrator>"),
       {{"quad.obj", testing::kQuadObj}}, {}, {"scene.xml:2:", "photonRadius"}},
      {"ttest_reference_count", "<test type=\"ttest\">\n  <string name=\"references\" value=\"0.5, 0.5\"/>\n  <string name=\"angles\" value=\"30\"/>\n  <bsdf type=\"diffuse\"/>\n</test>\n",
       {}, {}, {"scene.xml:2:", "references"}},
      {"chi2test_unknown_child", "<test type=\"chi2test\">\n  <scene/>\n</test>\n", {}, {}, {"scene.xml:2:"}},
      {"unknown_aov", "", {}, "render '{dir}/scene.xml' --aov albedo,motion", {"motion"}, 2},
      {"unknown_warp", "", {}, "warptest spiral", {"spiral"}, 2},
      // Ray files (binary: no lines, the message names the file and the field).
      {"truncated_rays", "", {{"quad.obj", testing::kQuadObj}, {"t.rays", rays_truncated}},
       "trace '{dir}/quad.obj' '{dir}/t.rays' -o '{dir}/out.hits'", {"t.rays", "truncated"}},
      {"huge_ray_count", "", {{"quad.obj", testing::kQuadObj}, {"h.rays", rays_lying_count}},
       "trace '{dir}/quad.obj' '{dir}/h.rays' -o '{dir}/out.hits'", {"h.rays", "records"}},
      {"rays_bad_magic", "", {{"quad.obj", testing::kQuadObj}, {"m.rays", "HITS" + std::string(28, '\0')}},
       "trace '{dir}/quad.obj' '{dir}/m.rays' -o '{dir}/out.hits'", {"m.rays", "magic"}},
      // Command-line mistakes exit 2.
      {"spp_zero", "", {}, "render '{dir}/scene.xml' --spp 0", {"--spp"}, 2},
      {"spp_too_large", "", {}, "render '{dir}/scene.xml' --spp 99999999999", {"--spp"}, 2},
  };
}

std::string Substitute(std::string text, const std::string& dir) {
  for (size_t at; (at = text.find("{dir}")) != std::string::npos;) text.replace(at, 5, dir);
  return text;
}

// Names the case in gtest's messages instead of dumping the struct's bytes.
void PrintTo(const BadInput& c, std::ostream* os) { *os << c.name; }

class BadInputTest : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputTest, FailsCleanlyNamingTheLocation) {
  const BadInput& c = GetParam();
  TempDir dir;
  const std::string arguments = c.arguments.empty() ? "render '{dir}/scene.xml'" : c.arguments;
  if (arguments.find("scene.xml") != std::string::npos) WriteFile(dir.File("scene.xml"), c.scene);
  for (const auto& [name, text] : c.files) {
    const std::filesystem::path path = dir.File(name);
    std::filesystem::create_directories(path.parent_path());
    if (text == "<fifo>") ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
    else WriteFile(path.string(), text);
  }
  // `timeout`: a case that hangs (say on a FIFO) fails instead of stalling the suite.
  const std::string prefix = c.env.empty() ? "" : c.env + " ";
  const std::string command = Substitute(arguments, dir.path().string());
  const testing::CommandResult r = testing::RunLanesBinary(command, prefix + "timeout 60 ");
  EXPECT_EQ(r.status, c.status) << command << "\n" << r.output;
  for (const std::string& want : c.expect)
    EXPECT_NE(r.output.find(Substitute(want, dir.path().string())), std::string::npos)
        << "expected '" << want << "' in:\n" << r.output;
  if (c.status == 1) {
    EXPECT_NE(r.output.find("lanes: error: "), std::string::npos) << r.output;
  }
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir.path())) {
    const std::string name = e.path().filename().string();
    if (c.files.count(std::filesystem::relative(e.path(), dir.path()).string())) continue;  // an input
    for (const char* written : {".exr", ".png", ".tmp", ".hits", ".partial"})
      EXPECT_EQ(name.find(written), std::string::npos) << "left behind: " << e.path();
  }
}

INSTANTIATE_TEST_SUITE_P(Table, BadInputTest, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<BadInput>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace lanes
