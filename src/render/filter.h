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
  /// The weight from a table of kTableSize entries over [0, radius] (what the film uses,
  /// as Nori does, so that splatting costs no transcendental calls).
  float EvalTabulated(float x) const {
    float ax = x < 0 ? -x : x;
    int i = int(ax * table_scale_);
    return i < kTableSize ? table_[i] : 0.0f;
  }

  static constexpr int kTableSize = 1024;
  /// EvalTabulated's table and index scale, for vectorised lookups (simd/splat.h).
  const float* table() const { return table_.data(); }
  float table_scale() const { return table_scale_; }

 private:
  ReconstructionFilter(Kind kind, float radius, float p0, float p1);
  Kind kind_;
  float radius_;
  float p0_, p1_;  // gaussian: stddev, unused; mitchell: B, C
  float table_scale_;
  std::vector<float> table_;
};

}  // namespace lanes
