// Kernel selection for the Accel facade. Until the wide-BVH SIMD kernels land, every kernel
// name maps onto the binary tree's scalar traversal.
#include "accel/accel.h"

namespace lanes {

namespace {
constexpr std::pair<TraceKernel, const char*> kKernelNames[] = {
    {TraceKernel::kAuto, "auto"},         {TraceKernel::kSingle, "single"},
    {TraceKernel::kPacket4, "packet4"},   {TraceKernel::kPacket8, "packet8"},
    {TraceKernel::kPacket16, "packet16"}, {TraceKernel::kHybrid, "hybrid"},
};
}  // namespace

bool ParseTraceKernel(const std::string& name, TraceKernel* out) {
  for (const auto& [kernel, n] : kKernelNames)
    if (name == n) {
      *out = kernel;
      return true;
    }
  return false;
}

const char* TraceKernelName(TraceKernel kernel) {
  for (const auto& [k, n] : kKernelNames)
    if (k == kernel) return n;
  return "?";
}

Accel Accel::Build(std::span<const MeshSoA* const> meshes, const AccelOptions& options) {
  return Build(meshes);
}

void Accel::Intersect(const RayBatch& rays, HitBatch* hits, TraceKernel kernel) const {
  Intersect(rays, hits);
}

void Accel::Occluded(const RayBatch& rays, std::vector<uint8_t>* occluded, TraceKernel kernel) const {
  Occluded(rays, occluded);
}

}  // namespace lanes
