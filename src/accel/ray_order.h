#pragma once
// Reordering an incoherent batch of rays before it is traced (issue: incoherent batches made
// coherent): rays sorted by direction octant, then along a Morton curve through their
// origins, so that neighbours in the batch start near each other and head the same general
// way, and walk the same nodes while those are in cache (Pharr et al., "Rendering Complex
// Scenes with Memory-Coherent Ray Tracing", 1997, for the principle; pbrt-v4's wavefront and
// Moon et al. 2010, "Cache-Oblivious Ray Reordering", for keys of this kind).

#include <cstdint>
#include <vector>

#include "core/ray_batch.h"

namespace lanes {

/// Fills *order with the batch's indices sorted by (direction octant, Morton code of the
/// origin quantised to 10 bits an axis within the origins' bounds), stably, so that the
/// order depends only on the rays. Non-finite origins sort last in their octant.
void SortRaysForCoherence(const RayBatch& rays, std::vector<uint32_t>* order);

/// out[i] = rays[order[i]].
void GatherRays(const RayBatch& rays, const std::vector<uint32_t>& order, RayBatch* out);

}  // namespace lanes
