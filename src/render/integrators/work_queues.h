#pragma once
// The work queues of the wavefront integrators, structure of arrays: each stage of a bounce
// reads one queue and pushes into the next (the shape of pbrt-v4's wavefront integrator:
// escaped rays, emission at hits, material sampling, shadow rays). A queue is filled by
// Reset(capacity), then one Push per item writing all of its fields; Close() trims the
// arrays to the items pushed, which a queue of rays needs before it is traced.

#include <cstdint>
#include <vector>

#include "core/ray_batch.h"
#include "core/vec.h"
#include "render/assembly/scene.h"

namespace lanes {

/// One live path: the segment it traces next and what it carries along.
struct PathItem {
  Ray ray;
  Vec3 throughput{1.0f};   ///< product of sampling weights so far (Russian roulette included)
  uint32_t owner = 0;      ///< camera sample index
  float prev_pdf = 0.0f;   ///< solid-angle pdf of the BSDF sample that made the ray
  bool prev_delta = true;  ///< the ray came from the camera or a delta lobe
  float eta_scale = 1.0f;  ///< product of relative IORs crossed (for Russian roulette)
};

/// The live paths of a wavefront. A path's slot changes every bounce (the paths that
/// continue are pushed anew), `owner` says which camera sample it belongs to.
struct PathQueue {
  RayBatch rays;
  std::vector<Vec3> throughput;
  std::vector<uint32_t> owner;
  std::vector<float> prev_pdf;
  std::vector<uint8_t> prev_delta;
  std::vector<float> eta_scale;

  size_t size() const { return count_; }
  /// One path per camera ray, path i owned by sample i.
  void StartCamera(const RayBatch& camera_rays) {
    Resize(camera_rays.size());
    rays = camera_rays;
    count_ = camera_rays.size();
    const PathItem camera;
    for (size_t i = 0; i < count_; ++i) {
      throughput[i] = camera.throughput;
      owner[i] = uint32_t(i);
      prev_pdf[i] = camera.prev_pdf;
      prev_delta[i] = camera.prev_delta ? 1 : 0;  // emission the camera ray finds is never double counted
      eta_scale[i] = camera.eta_scale;
    }
  }
  /// Empties the queue, with room for `capacity` pushes.
  void Reset(size_t capacity) {
    Resize(capacity);
    count_ = 0;
  }
  void Push(const PathItem& item) {
    const size_t i = count_++;
    rays.Set(i, item.ray);
    throughput[i] = item.throughput;
    owner[i] = item.owner;
    prev_pdf[i] = item.prev_pdf;
    prev_delta[i] = item.prev_delta ? 1 : 0;
    eta_scale[i] = item.eta_scale;
  }
  /// Ends the pushes: the arrays hold the paths pushed, ready to be traced.
  void Close() { Resize(count_); }

 private:
  void Resize(size_t n) {
    rays.Resize(n);
    throughput.resize(n);
    owner.resize(n);
    prev_pdf.resize(n);
    prev_delta.resize(n);
    eta_scale.resize(n);
  }
  size_t count_ = 0;
};

/// Paths whose segment reached a surface: the path's slot in its PathQueue and where it hit.
/// The surface is found once and read by the emission and material stages.
struct SurfaceHitQueue {
  std::vector<uint32_t> slot;
  std::vector<Vec3> p, ng, ns, dp_du, dp_dv;
  std::vector<Vec2> uv;
  std::vector<uint32_t> mesh, triangle;
  std::vector<Vec2> bary;

  size_t size() const { return count_; }
  /// Empties the queue, with room for `capacity` pushes.
  void Reset(size_t capacity) {
    for (auto* a : {&slot, &mesh, &triangle}) a->resize(capacity);
    for (auto* a : {&p, &ng, &ns, &dp_du, &dp_dv}) a->resize(capacity);
    for (auto* a : {&uv, &bary}) a->resize(capacity);
    count_ = 0;
  }
  void Push(uint32_t path_slot, const SurfacePoint& s) {
    const size_t i = count_++;
    slot[i] = path_slot;
    p[i] = s.p;
    ng[i] = s.ng;
    ns[i] = s.ns;
    uv[i] = s.uv;
    mesh[i] = s.mesh;
    triangle[i] = s.triangle;
    bary[i] = s.bary;
    dp_du[i] = s.dp_du;
    dp_dv[i] = s.dp_dv;
  }
  SurfacePoint Surface(size_t i) const {
    return SurfacePoint{p[i], ng[i], ns[i], uv[i], mesh[i], triangle[i], bary[i], dp_du[i], dp_dv[i]};
  }

 private:
  size_t count_ = 0;
};

/// Shadow rays with the camera sample each belongs to and what it adds there if nothing
/// blocks it; TraceShadowRays fills `occluded`.
struct ShadowQueue {
  RayBatch rays;
  std::vector<uint32_t> owner;
  std::vector<Vec3> value;
  std::vector<uint8_t> occluded;  ///< per ray, after TraceShadowRays: 1 if something blocks it

  size_t size() const { return count_; }
  /// Empties the queue, with room for `capacity` pushes.
  void Reset(size_t capacity) {
    Resize(capacity);
    count_ = 0;
  }
  void Push(const Ray& ray, uint32_t ray_owner, Vec3 ray_value) {
    const size_t i = count_++;
    rays.Set(i, ray);
    owner[i] = ray_owner;
    value[i] = ray_value;
  }
  /// Ends the pushes: the arrays hold the rays pushed, ready to be traced.
  void Close() { Resize(count_); }

 private:
  void Resize(size_t n) {
    rays.Resize(n);
    owner.resize(n);
    value.resize(n);
  }
  size_t count_ = 0;
};

/// Closes the queue and traces its rays with the any-hit query into queue->occluded.
inline void TraceShadowRays(const Scene& scene, ShadowQueue* queue) {
  queue->Close();
  scene.accel->Occluded(queue->rays, &queue->occluded);
}

}  // namespace lanes
