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
  /// Traces `rays` through every width and kernel; aborts (LANES_CHECK) on any answer that
  /// differs from brute force, closest hits up to a tie (another triangle at the same t,
  /// 1e-6 relative, as in the accel tests).
  void Check(const RayBatch& rays) const;

 private:
  std::span<const MeshSoA* const> meshes_;
  std::vector<Accel> accels_;
};

/// One-shot form of ReferenceScene: builds `meshes` at every BVH width (2, 4, 8, 16), traces `rays` through every kernel, and
/// aborts (LANES_CHECK) where a closest hit or an any-hit answer differs from brute force.
/// Closest hits may differ only at a tie: another triangle at the same t (1e-6 relative), as
/// in the accel tests.
void CheckAgainstBruteForce(std::span<const MeshSoA* const> meshes, const RayBatch& rays);

}  // namespace lanes::fuzz
