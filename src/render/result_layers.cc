#include "render/result_layers.h"

#include <string>
#include <utility>

namespace lanes {

std::vector<ImageLayer> TakeResultLayers(RenderResult* result, const AovRequest& aovs, const AovNames& names) {
  std::vector<ImageLayer> layers;
  if (aovs.albedo) layers.push_back({names.albedo, {"R", "G", "B"}, std::move(result->albedo)});
  if (aovs.normal) layers.push_back({names.normal, {"X", "Y", "Z"}, std::move(result->normal)});
  if (aovs.depth) layers.push_back({names.depth, {names.depth_channel}, std::move(result->depth)});
  if (!result->alpha.empty()) layers.push_back({"", {"A"}, std::move(result->alpha)});
  if (!result->moment2.empty()) {
    const std::string& label = result->moment_label;
    std::vector<float> variance(result->moment2.size());
    for (size_t k = 0; k < variance.size(); ++k)
      variance[k] = result->moment2[k] - result->rgb[k] * result->rgb[k];
    layers.push_back({label, {"R", "G", "B"}, result->rgb});
    layers.push_back({"m2_" + label, {"R", "G", "B"}, std::move(result->moment2)});
    layers.push_back({"var_" + label, {"R", "G", "B"}, std::move(variance)});
  }
  return layers;
}

}  // namespace lanes
