#pragma once
// What an Accel holds, shared by the facade's build (accel.cc) and its kernel dispatch
// (trace_kernel.cc). Private to src/accel.

#include "accel/accel.h"
#include <memory>

#include "accel/bvh2.h"
#include "accel/instance_trace.h"
#include "accel/leaf_triangles.h"
#include "accel/wide_bvh.h"

namespace lanes {

class AccelImpl {
 public:
  /// Width 2: the binary tree and its leaf-ordered triangles, walked by the scalar
  /// traversal. Wider: both are released once collapsed, and `wide` is all that is traced.
  Bvh2 bvh;  // prim_indices dropped after packing: tris.prim carries the global ids
  LeafTriangles tris;
  WideBvh wide;  // width 0 for the binary path
  BvhStats stats;
  std::unique_ptr<InstanceLevel> instances;  ///< the top level, if SetInstances() added one
};

}  // namespace lanes
