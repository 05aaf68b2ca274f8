#pragma once
// Image reconstruction filters: Nori's, and Mitsuba 3's rfilters (box, tent, gaussian,
// mitchell, lanczos) with their parameters.

#include <string>
#include <vector>

namespace lanes {

/// A separable reconstruction filter, weight(x)·weight(y), zero beyond radius(). The film
/// divides each pixel's weighted sum by its sum of weights, so filters need no normalisation
/// and may have negative lobes (mitchell, lanczos).
class ReconstructionFilter {
 public:
  enum class Kind { kGaussian, kBox, kTent, kMitchell, kLanczos };

  /// Radii must be positive (Error otherwise); the scene loaders allow up to 7, which the
  /// film's memory estimate and the splat kernel's fast path assume (ImageBlock::PutBatch).
  /// Nori's defaults: gaussian radius 2, stddev 0.5; mitchell radius 2, B = C = 1/3;
  /// box radius 0.5; tent radius 1. Mitsuba's are the same but for the gaussian, which
  /// Mitsuba cuts at 4·stddev (MitsubaGaussian); its mitchell has radius 2.
  /// gaussian: exp(−x²/2σ²) − exp(−r²/2σ²), clamped at 0.
  static ReconstructionFilter Gaussian(float radius = 2.0f, float stddev = 0.5f);
  /// Mitsuba's gaussian: Gaussian(4·stddev, stddev).
  static ReconstructionFilter MitsubaGaussian(float stddev = 0.5f);
  /// 1 for |x| <= radius.
  static ReconstructionFilter Box(float radius = 0.5f);
  /// max(0, 1 − |x|/radius).
  static ReconstructionFilter Tent(float radius = 1.0f);
  /// Mitchell and Netravali's cubic of |2x/radius| (1988).
  static ReconstructionFilter Mitchell(float radius = 2.0f, float b = 1.0f / 3, float c = 1.0f / 3);
  /// Mitsuba's lanczos: sinc(x)·sinc(x/lobes) (sinc(x) = sin(πx)/(πx)), radius = lobes.
  static ReconstructionFilter Lanczos(int lobes = 3);

  Kind kind() const { return kind_; }
  const char* name() const;
  float radius() const { return radius_; }
  /// The exact 1D weight at offset x from the sample.
  float Eval(float x) const;
  /// The weight the film uses: linear interpolation in a table of kTableCells cells over
  /// [0, radius], as Nori tabulates its filters so that splatting costs no transcendental
  /// calls. Within 5e-3 of Eval() for the smooth filters and 1e-2 for lanczos' sharper
  /// central lobe (Nori's own table, 32 cells read without interpolation, is off by up to
  /// 0.08 for the Gaussian). 32 cells, so that a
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
  float p0_, p1_;  // gaussian: stddev, unused; mitchell: B, C; others unused
  float table_scale_;
  std::vector<float> base_, slope_;
};

}  // namespace lanes
