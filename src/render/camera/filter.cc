// No contraction: EvalTabulated() must round exactly as the splat kernel does.
#pragma GCC optimize("fp-contract=off")

#include "render/camera/filter.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/vec.h"

namespace lanes {

ReconstructionFilter::ReconstructionFilter(Kind kind, float radius, float p0, float p1)
    : kind_(kind), radius_(radius), p0_(p0), p1_(p1) {
  if (!(radius_ > 0 && std::isfinite(radius_)))
    throw Error(std::string(name()) + " filter: radius " + std::to_string(radius_) + " is not positive");
  table_scale_ = float(kTableCells) / radius_;
  base_.resize(kTableCells);
  slope_.resize(kTableCells);
  // Knots at the cell boundaries; the last one is the weight at the radius itself.
  for (int i = 0; i < kTableCells; ++i) {
    base_[i] = Eval(float(i) * radius_ / float(kTableCells));
    slope_[i] = Eval(float(i + 1) * radius_ / float(kTableCells)) - base_[i];
  }
}

float ReconstructionFilter::EvalTabulated(float x) const {
  // The same float operations as TabulatedWeight() in simd/splat.cc, which must match this
  // bit for bit (this file is compiled without contraction for that reason).
  const float u = std::fabs(x) * table_scale_;
  if (!(u < float(kTableCells))) return 0.0f;  // beyond the radius, or NaN
  const int i = int(u);
  return base_[i] + (u - float(i)) * slope_[i];
}

ReconstructionFilter ReconstructionFilter::Gaussian(float radius, float stddev) {
  return ReconstructionFilter(Kind::kGaussian, radius, stddev, 0);
}
ReconstructionFilter ReconstructionFilter::MitsubaGaussian(float stddev) { return Gaussian(4.0f * stddev, stddev); }
ReconstructionFilter ReconstructionFilter::Box(float radius) { return ReconstructionFilter(Kind::kBox, radius, 0, 0); }
ReconstructionFilter ReconstructionFilter::Tent(float radius) { return ReconstructionFilter(Kind::kTent, radius, 0, 0); }
ReconstructionFilter ReconstructionFilter::Lanczos(int lobes) {
  if (lobes < 1) throw Error("lanczos filter: lobes must be at least 1, got " + std::to_string(lobes));
  return ReconstructionFilter(Kind::kLanczos, float(lobes), 0, 0);
}
ReconstructionFilter ReconstructionFilter::Mitchell(float radius, float b, float c) {
  return ReconstructionFilter(Kind::kMitchell, radius, b, c);
}

const char* ReconstructionFilter::name() const {
  switch (kind_) {
    case Kind::kGaussian: return "gaussian";
    case Kind::kBox: return "box";
    case Kind::kTent: return "tent";
    case Kind::kMitchell: return "mitchell";
    case Kind::kLanczos: return "lanczos";
  }
  return "?";
}

float ReconstructionFilter::Eval(float x) const {
  const float ax = std::fabs(x);
  if (ax > radius_) return 0.0f;
  switch (kind_) {
    case Kind::kGaussian: {
      const float alpha = -1.0f / (2.0f * p0_ * p0_);
      return std::max(0.0f, std::exp(alpha * x * x) - std::exp(alpha * radius_ * radius_));
    }
    case Kind::kBox:
      return 1.0f;
    case Kind::kTent:
      return std::max(0.0f, 1.0f - ax / radius_);  // radius 1: Nori's 1 − |x|, bit for bit
    case Kind::kLanczos: {
      // Below float epsilon the quotient is 0/0; its limit is 1.
      if (ax < 0x1p-24f) return 1.0f;
      const float x1 = kPi * ax, x2 = x1 / radius_;
      return std::sin(x1) * std::sin(x2) / (x1 * x2);
    }
    case Kind::kMitchell: {
      // Mitchell & Netravali 1988, "Reconstruction Filters in Computer Graphics", of |2x/r|.
      const float b = p0_, c = p1_;
      const float t = std::fabs(2.0f * x / radius_), t2 = t * t, t3 = t2 * t;
      if (t < 1)
        return ((12 - 9 * b - 6 * c) * t3 + (-18 + 12 * b + 6 * c) * t2 + (6 - 2 * b)) / 6.0f;
      if (t < 2)
        return ((-b - 6 * c) * t3 + (6 * b + 30 * c) * t2 + (-12 * b - 48 * c) * t + (8 * b + 24 * c)) / 6.0f;
      return 0.0f;
    }
  }
  return 0.0f;
}

}  // namespace lanes
