#pragma once
// The live paths of a wavefront, structure of arrays. A path's slot changes every bounce
// (live paths are compacted), `owner` says which camera sample it belongs to.

#include <cstdint>
#include <vector>

#include "core/ray_batch.h"
#include "core/vec.h"

namespace lanes {

struct PathState {
  RayBatch rays;                   ///< the next segment of each live path
  std::vector<Vec3> throughput;    ///< product of sampling weights so far (Russian roulette included)
  std::vector<uint32_t> owner;     ///< camera sample index
  std::vector<float> prev_pdf;     ///< solid-angle pdf of the BSDF sample that made the ray
  std::vector<uint8_t> prev_delta; ///< 1 if the ray came from the camera or a delta lobe
  std::vector<float> eta_scale;    ///< product of relative IORs crossed (for Russian roulette)

  size_t size() const { return owner.size(); }
  void Resize(size_t n) {
    rays.Resize(n);
    throughput.resize(n);
    owner.resize(n);
    prev_pdf.resize(n);
    prev_delta.resize(n);
    eta_scale.resize(n);
  }
};

}  // namespace lanes
