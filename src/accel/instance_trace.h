#pragma once
// The top level of a two-level BVH: instances of groups, each group one Accel in its own
// object space, traced for every instance by transforming the rays (Accel::SetInstances).
// Private to src/accel.

#include <cstdint>
#include <vector>

#include "accel/accel.h"
#include "accel/bvh2.h"

namespace lanes {

class InstanceLevel {
 public:
  /// See Accel::SetInstances for the arguments' meaning.
  InstanceLevel(std::vector<Accel> groups, std::span<const BBox> group_bounds,
                std::vector<AccelInstance> instances);

  /// Folds the instances' closest hits into `hits`, which hold the base tree's.
  void Intersect(const RayBatch& rays, HitBatch* hits, TraceKernel kernel, const TraceOptions& options) const;
  /// Sets occluded[i] = 1 for rays not yet occluded that hit an instance within [tnear, tfar].
  void Occluded(const RayBatch& rays, std::vector<uint8_t>* occluded, TraceKernel kernel,
                const TraceOptions& options) const;

 private:
  /// Per instance, the rays (indices into `rays`) that enter its world box within
  /// [tnear, min(tfar, tmax[i])] (tmax: the closest hit so far, or null).
  std::vector<std::vector<uint32_t>> RaysPerInstance(const RayBatch& rays, const float* tmax,
                                                     const std::vector<uint8_t>* skip) const;
  /// The rays `which` of `rays` in instance k's group space, tfar clipped to tmax (or null).
  RayBatch ToGroupSpace(const RayBatch& rays, const std::vector<uint32_t>& which, size_t k,
                        const float* tmax) const;

  std::vector<Accel> groups_;
  std::vector<AccelInstance> instances_;
  std::vector<Transform> to_group_;  ///< each instance's inverse to_world
  std::vector<BBox> world_boxes_;    ///< each instance's world box, padded
  Bvh2 top_;                         ///< over world_boxes_
};

}  // namespace lanes
