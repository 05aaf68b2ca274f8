// FuzzSceneXml: the scene reader and assembler, and a tiny render of what they accept.

#include <tbb/task_arena.h>

#include <string>
#include <string_view>

#include "core/error.h"
#include "core/log.h"
#include "fuzz/fuzz_targets.h"
#include "render/renderer.h"
#include "render/assembly/scene.h"
#include "render/assembly/scene_loader.h"
#include "render/samplers/sampler.h"
#include "scene/scene_node.h"
#include "scene/xml_reader.h"

namespace lanes::fuzz {
namespace {

// Rendering is there to reach the integrators' and camera's handling of odd parameters, not
// to spend the run: bigger requests are only assembled.
constexpr uint64_t kMaxRenderedSamples = 4096;
constexpr int kMaxPhotons = 20000;

}  // namespace

void FuzzSceneXml(std::span<const uint8_t> data) {
  SetWarningsEnabled(false);
  const std::string_view text(reinterpret_cast<const char*>(data.data()), data.size());
  // A path in fuzz/data/, so relative mesh names (quad.obj, tetra.obj) load real meshes.
  const std::string path = std::string(LANES_SOURCE_DIR) + "/fuzz/data/fuzz.xml";
  try {
    const std::unique_ptr<SceneNode> root = ParseSceneText(text, path);
    LANES_CHECK(root != nullptr);
    if (root->tag != "scene") return;
    Scene scene = AssembleScene(*root, path);
    // The sampler's rounded count is what renders (an orthogonal array may need more).
    const int spp = MakeSampler(scene.sampler, SamplerFrame{scene.camera.width(), scene.camera.height()})->sample_count();
    const uint64_t samples = uint64_t(scene.camera.width()) * uint64_t(scene.camera.height()) * uint64_t(spp);
    if (samples > kMaxRenderedSamples || scene.meshes.empty()) return;
    // The photon map is traced in the build; a big one is only assembled, like a big image.
    for (const auto& child : root->children)
      if (child->tag == "integrator" && child->type == "photonmapper" &&
          child->properties.GetInteger("photonCount", 1000000) > kMaxPhotons)
        return;
    tbb::task_arena(1).execute([&] {
      scene.BuildAccel();
      const RenderResult result = Render(scene, RenderOptions{});
      LANES_CHECK(result.rgb.size() == size_t(result.width) * size_t(result.height) * 3);
    });
  } catch (const Error&) {
  }
}

}  // namespace lanes::fuzz
