#pragma once
// Pinhole camera rays for a batch of image samples, vectorised over the samples. Plain C++:
// Highway types stay inside simd/.

#include <cstddef>
#include <span>

#include "core/vec.h"

namespace lanes {

/// What PerspectiveCamera::GenerateRay needs, in float.
struct PinholeCamera {
  float width = 1, height = 1;  ///< image size in pixels
  float inv_cot = 1;            ///< tan(fov / 2)
  float aspect = 1;             ///< width / height
  float offset_x = 0, offset_y = 0;  ///< principal point offset, fractions of the image
  float linear[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< camera-to-world 3x3, row-major
  float origin[3] = {0, 0, 0};
  float near_clip = 0, far_clip = 0;
  bool rigid = false;  ///< linear is a rotation: no renormalisation after it
};

/// Where the rays go: ray i of the batch to element i of each array.
struct RayArrays {
  float *ox, *oy, *oz, *dx, *dy, *dz, *tnear, *tfar;
};

/// The ray through each pixel-space sample, with exactly the arithmetic of
/// PerspectiveCamera::GenerateRay (IEEE division and square root, no fused multiply-adds),
/// so the rays are bit-identical to it. One dynamic dispatch per call.
void GeneratePinholeRays(const PinholeCamera& camera, std::span<const Vec2> samples,
                         const RayArrays& out);

}  // namespace lanes
