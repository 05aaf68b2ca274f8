#pragma once
// Filter splatting of a batch of film samples into one tile's accumulation buffer, vectorised
// over each footprint row's pixels and channels. Plain C++: Highway types stay inside simd/.

#include <cstddef>
#include <span>

#include "core/vec.h"

namespace lanes {

/// Floats SplatSamples may touch past the last pixel of its buffer (one widest vector).
inline constexpr int kSplatPadFloats = 16;

/// Cells of the filter table (ReconstructionFilter::kTableCells).
inline constexpr int kSplatTableCells = 32;

/// Where SplatSamples accumulates, and the tabulated 1D filter weight it uses. The buffer
/// holds (r, g, b, weight) sums per stored pixel, rows `pitch` pixels apart.
struct SplatTarget {
  /// Rows `pitch` floats·4 apart. Whole vectors of up to 16 floats are read and written back
  /// from a footprint row's first pixel on, unchanged past its end: the buffer must hold
  /// kSplatPadFloats more floats after its last pixel.
  float* data = nullptr;
  int width = 0, height = 0, pitch = 0;  ///< stored pixels; pitch >= width
  /// Image position of stored pixel (0, 0)'s lower corner: a sample at image position p
  /// lands at stored coordinates p − 0.5 − origin, where stored pixel centre i sits at i.
  float origin_x = 0, origin_y = 0;
  float radius = 0;
  /// The weight at offset x, with u = |x|·table_scale and i = int(u), is
  /// base[i] + (u − i)·slope[i] for u < kSplatTableCells, else 0
  /// (ReconstructionFilter::EvalTabulated).
  const float* base = nullptr;
  const float* slope = nullptr;
  float table_scale = 0;
};

/// Adds w(dx)·w(dy)·(r, g, b, 1) of every sample, in order, to each stored pixel whose centre
/// is within the radius, with exactly the arithmetic of a scalar splat (weight wx·wy, then
/// weight·channel; no fused multiply-adds), so the sums are bit-identical to a one-sample-at-
/// a-time loop in the same order. Footprints are cut to min(16, floor(2·radius) + 1) columns
/// and rows: ImageBlock::Put cuts columns at 16 too, and more rows or columns can only come
/// from rounding in position ± radius, at offsets of about the radius. A radius below 8
/// never needs more than 16. Widths and heights are below 2^20, and samples beyond ±2^21 land
/// nowhere (as none of their footprints reaches the buffer). One dynamic dispatch per call.
/// Pixels near a footprint may get ±0 added, which keeps any sum's bits but −0's: the buffer
/// (pad included) must hold no −0, true of one that started at +0 and only had sums added
/// (a sum rounds to −0 only if both terms are −0). Samples of one pixel passed next to each
/// other, as the renderer does, are fastest: they are added in registers.
void SplatSamples(const SplatTarget& target, std::span<const Vec2> positions,
                  std::span<const Vec3> radiance);

}  // namespace lanes
