#pragma once
// Nori's image reconstruction filters.

#include <string>
#include <vector>

namespace lanes {

/// A separable reconstruction filter, weight(x)·weight(y), zero beyond radius().
class ReconstructionFilter {
 public:
  enum class Kind { kGaussian, kBox, kTent, kMitchell };

  /// Nori's defaults: gaussian radius 2, stddev 0.5; mitchell radius 2, B = C = 1/3;
  /// box radius 0.5; tent radius 1.
  static ReconstructionFilter Gaussian(float radius = 2.0f, float stddev = 0.5f);
  static ReconstructionFilter Box();
  static ReconstructionFilter Tent();
  static ReconstructionFilter Mitchell(float radius = 2.0f, float b = 1.0f / 3, float c = 1.0f / 3);

  Kind kind() const { return kind_; }
  const char* name() const;
  float radius() const { return radius_; }
  /// The exact 1D weight at offset x from the sample.
  float Eval(float x) const;
  /// The weight the film uses: linear interpolation in a table of kTableCells cells over
  /// [0, radius], as Nori tabulates its filters so that splatting costs no transcendental
  /// calls. Within 5e-3 of Eval() for the smooth filters (Nori's own table, 32 cells read
  /// without interpolation, is off by up to 0.08 for the Gaussian). 32 cells, so that a
  /// vector target holds the table in two or four registers instead of gathering from it.
  float EvalTabulated(float x) const;

  static constexpr int kTableCells = 32;
  /// EvalTabulated's knots: cell i runs from base()[i] with slope()[i] per cell (the
  /// weight at u = |x|·table_scale() is base[i] + (u − i)·slope[i], i = int(u)), for
  /// vectorised lookups (simd/splat.h).
  const float* base() const { return base_.data(); }
  const float* slope() const { return slope_.data(); }
  float table_scale() const { return table_scale_; }

 private:
  ReconstructionFilter(Kind kind, float radius, float p0, float p1);
  Kind kind_;
  float radius_;
  float p0_, p1_;  // gaussian: stddev, unused; mitchell: B, C
  float table_scale_;
  std::vector<float> base_, slope_;
};

}  // namespace lanes
