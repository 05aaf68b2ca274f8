#include "accel/instance_trace.h"

#include <algorithm>
#include <cmath>

#include "accel/accel_impl.h"
#include "accel/binned_sah_builder.h"
#include "accel/bvh_traversal.h"
#include "core/error.h"

namespace lanes {
namespace {

/// The world box of an object-space box under to_world, padded by a small relative margin so
/// that rounding in the corners' transform cannot cull a ray the group's own robust traversal
/// would hit.
BBox WorldBox(const BBox& local, const Transform& to_world) {
  BBox world = TransformBox(local, to_world);
  if (world.Empty()) return world;
  const float pad = 1e-5f * (MaxComponent(Max(Abs(world.min), Abs(world.max))) + Length(world.Extent()));
  world.min = world.min - Vec3(pad);
  world.max = world.max + Vec3(pad);
  return world;
}

}  // namespace

InstanceLevel::InstanceLevel(std::vector<Accel> groups, std::span<const BBox> group_bounds,
                             std::vector<AccelInstance> instances)
    : groups_(std::move(groups)), instances_(std::move(instances)) {
  if (group_bounds.size() != groups_.size()) throw Error("instancing needs one bounding box per group");
  TreeVector<BBox> boxes;
  TreeVector<Vec3> centroids;
  for (const AccelInstance& instance : instances_) {
    if (instance.group >= groups_.size()) throw Error("an instance names a group that does not exist");
    Transform inverse;
    if (!Transform::FromMatrix(instance.to_world.inverse_matrix(), &inverse))
      throw Error("an instance's to_world is not invertible");
    to_group_.push_back(inverse);
    world_boxes_.push_back(WorldBox(group_bounds[instance.group], instance.to_world));
    boxes.push_back(world_boxes_.back());
    centroids.push_back(world_boxes_.back().Empty() ? Vec3(0.0f) : world_boxes_.back().Center());
  }
  // One instance per leaf: each leaf's instance box is tested anyway.
  BinnedSahConfig config;
  config.max_leaf_size = 1;
  if (!boxes.empty()) top_ = BuildBinnedSah(boxes, centroids, config);
}

std::vector<std::vector<uint32_t>> InstanceLevel::RaysPerInstance(const RayBatch& rays, const float* tmax,
                                                                  const std::vector<uint8_t>* skip) const {
  std::vector<std::vector<uint32_t>> per_instance(instances_.size());
  if (top_.nodes.empty()) return per_instance;
  uint32_t stack[kBvhMaxDepth + 2];
  for (size_t i = 0; i < rays.size(); ++i) {
    if (skip && (*skip)[i]) continue;
    PreparedRay r;
    if (!PrepareRay(rays.Get(i), &r)) continue;
    const float far = tmax ? std::min(rays.tfar[i], tmax[i]) : rays.tfar[i];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Bvh2Node& node = top_.nodes[stack[--top]];
      float entry;
      if (!IntersectBox(r, node, far, &entry)) continue;
      if (!node.IsLeaf()) {
        stack[top++] = node.offset;
        stack[top++] = uint32_t(&node - top_.nodes.data()) + 1;
        continue;
      }
      for (uint32_t j = node.offset; j < node.offset + node.count; ++j) {
        const uint32_t k = top_.prim_indices[j];
        const BBox& b = world_boxes_[k];
        const float lo[3] = {b.min.x, b.min.y, b.min.z}, hi[3] = {b.max.x, b.max.y, b.max.z};
        if (IntersectBox(r, lo, hi, far, &entry)) per_instance[k].push_back(uint32_t(i));
      }
    }
  }
  return per_instance;
}

RayBatch InstanceLevel::ToGroupSpace(const RayBatch& rays, const std::vector<uint32_t>& which, size_t k,
                                     const float* tmax) const {
  const Transform& to_group = to_group_[k];
  RayBatch sub;
  sub.Resize(which.size());
  for (size_t j = 0; j < which.size(); ++j) {
    const uint32_t i = which[j];
    Ray ray = rays.Get(i);
    // The direction is not renormalised, so t measures the same point in both spaces.
    ray.origin = to_group.ApplyPoint(ray.origin);
    ray.direction = to_group.ApplyVector(ray.direction);
    if (tmax) ray.tfar = std::min(ray.tfar, tmax[i]);
    sub.Set(j, ray);
  }
  return sub;
}

void InstanceLevel::Intersect(const RayBatch& rays, HitBatch* hits, TraceKernel kernel,
                              const TraceOptions& options) const {
  const std::vector<std::vector<uint32_t>> per_instance = RaysPerInstance(rays, hits->t.data(), nullptr);
  // Transformed rays no longer share an origin the way the caller promised.
  TraceOptions sub_options = options;
  sub_options.coherent_run = 0;
  HitBatch sub_hits;
  for (size_t k = 0; k < instances_.size(); ++k) {
    const std::vector<uint32_t>& which = per_instance[k];
    if (which.empty()) continue;
    const RayBatch sub = ToGroupSpace(rays, which, k, hits->t.data());
    groups_[instances_[k].group].Intersect(sub, &sub_hits, kernel, sub_options);
    for (size_t j = 0; j < which.size(); ++j) {
      if (sub_hits.prim[j] == kInvalidPrim) continue;
      const uint32_t i = which[j];
      const uint32_t prim = instances_[k].prim_base + sub_hits.prim[j];
      // The lower global prim wins a tie, as within one tree.
      if (sub_hits.t[j] < hits->t[i] || (sub_hits.t[j] == hits->t[i] && prim < hits->prim[i])) {
        hits->t[i] = sub_hits.t[j];
        hits->u[i] = sub_hits.u[j];
        hits->v[i] = sub_hits.v[j];
        hits->prim[i] = prim;
      }
    }
  }
}

void InstanceLevel::Occluded(const RayBatch& rays, std::vector<uint8_t>* occluded, TraceKernel kernel,
                             const TraceOptions& options) const {
  const std::vector<std::vector<uint32_t>> per_instance = RaysPerInstance(rays, nullptr, occluded);
  TraceOptions sub_options = options;
  sub_options.coherent_run = 0;
  std::vector<uint8_t> sub_occluded;
  std::vector<uint32_t> open;
  for (size_t k = 0; k < instances_.size(); ++k) {
    // Rays an earlier instance already occluded need no more tests.
    open.clear();
    for (const uint32_t i : per_instance[k])
      if (!(*occluded)[i]) open.push_back(i);
    if (open.empty()) continue;
    const RayBatch sub = ToGroupSpace(rays, open, k, nullptr);
    groups_[instances_[k].group].Occluded(sub, &sub_occluded, kernel, sub_options);
    for (size_t j = 0; j < open.size(); ++j)
      if (sub_occluded[j]) (*occluded)[open[j]] = 1;
  }
}

void Accel::SetInstances(std::vector<Accel> groups, std::span<const BBox> group_bounds,
                         std::vector<AccelInstance> instances) {
  for (const Accel& group : groups)
    if (group.impl_->instances) throw Error("an instanced group cannot hold instances itself");
  impl_->instances = std::make_unique<InstanceLevel>(std::move(groups), group_bounds, std::move(instances));
}

}  // namespace lanes
