#pragma once
// The fuzzers' oracle for traced answers: every BVH width and kernel against brute force.

#include <span>
#include <vector>

#include "accel/accel.h"

#include "core/ray_batch.h"
#include "geometry/mesh_soa.h"

namespace lanes::fuzz {

/// `meshes` built once at every BVH width (2, 4, 8, 16), to check many ray sets against.
class ReferenceScene {
 public:
  /// Keeps the span: the meshes must outlive the object.
  explicit ReferenceScene(std::span<const MeshSoA* const> meshes);
  /// Traces `rays` through every width and kernel; aborts (LANES_CHECK) on any answer the
  /// double-precision brute force does not accept (RayVerdict: its answer within float
  /// rounding, or either answer where rounding decides).
  void Check(const RayBatch& rays) const;

 private:
  std::span<const MeshSoA* const> meshes_;
  std::vector<Accel> accels_;
};

/// One-shot form of ReferenceScene: builds `meshes` at every BVH width (2, 4, 8, 16), traces
/// `rays` through every kernel, and aborts (LANES_CHECK) where a closest hit or an any-hit
/// answer is not one the double-precision brute force accepts.
void CheckAgainstBruteForce(std::span<const MeshSoA* const> meshes, const RayBatch& rays);

}  // namespace lanes::fuzz
