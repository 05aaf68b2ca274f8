#pragma once
// The parts of lanes_bench that main() wires together: the Google Benchmark families and the
// two modes that run instead of them.

#include <string>
#include <vector>

#include "bench/bench_inputs.h"

namespace lanes::bench {

/// Build/lanes/<mesh>/bvh:<w>/threads:<t> and Build/embree/<mesh>/threads:<t>: BVH build time
/// (manual timing of the build call only) at 1 and 2 threads.
void RegisterBuildBenchmarks(const std::vector<MeshSpec>& meshes);
/// Trace/lanes/<mesh>/<kind>/<kernel>/bvh:<w>/simd:<target> and
/// Trace/embree/<mesh>/<kind>/<call>: one iteration is one pass over the kind's rays.
void RegisterTraceBenchmarks(const std::vector<MeshSpec>& meshes);
/// Film splatting of one tile per SIMD target (splat_bench.cc).
void RegisterSplatBenchmarks();

/// --quick: the every-configuration checks on small inputs (and Embree's), no timing.
/// Returns the exit status.
int RunQuickMode();
/// --simd-table [MESH.obj] [options as for `lanes bench-simd`]: the SIMD width table with
/// Embree ratios, printed and written as simd.csv. Returns the exit status.
int RunSimdTableMode(const std::vector<std::string>& args);
/// --path-table [--threads N] [--spp N]: path-tracing time and rays/s on the bundled Cornell box
/// and the dragon in it (when ../shared is there), wavefront against a single-ray loop.
int RunPathTableMode(const std::vector<std::string>& args);
/// --mesh-load-table MESH [--repeat N] [--out-dir DIR] [--keep]: the mesh written as binary
/// PLY (both byte orders), ascii PLY and .serialized into DIR (removed after, unless --keep),
/// and the median load time of each format against the original's; fails if a format loads a
/// different mesh.
int RunMeshLoadTableMode(const std::vector<std::string>& args);

/// --sampler-table [--threads N] [--spp N,...] [--scenes A,...] [--reference-spp N] [--size N]
/// [--seeds N]: relMSE of every sampler against a high-spp reference at equal spp on the
/// bundled Cornell box and its glossy variant, beside the independent sampler's
/// (sampler_bench.cc).
int RunSamplerTableMode(const std::vector<std::string>& args);

}  // namespace lanes::bench
