// Mitsuba 3's `orthogonal` sampler: orthogonal-array-based Latin hypercube sampling (Jarosz,
// Enayet, Kensler, Kilpatrick and Christensen 2019, "Orthogonal Array Sampling for Monte Carlo
// Rendering"). With strength t the count becomes p^t for the smallest prime p that reaches it;
// the samples form an orthogonal array OA(p^t, ·, p, t): any t of its columns (dimensions),
// projected, put one sample in each of the p^t cells of their grid, and each dimension alone
// is stratified into p^t strata (the "multi-jittered" offsets within each stratum).
// Strength 2 uses Bose's construction (p + 1 columns), other strengths Bush's (p columns).
// Dimensions beyond the array's columns come from the sample's PCG32, as Mitsuba's PCG32
// sampler underneath would give them. A 2D draw is two consecutive columns.

#include "core/error.h"
#include "render/samplers/sample_hashing.h"
#include "render/samplers/sampler.h"

namespace lanes {
namespace {

using sampling::BelowOne;
using sampling::DimensionKey;
using sampling::PermuteIndex;

bool IsPrime(uint32_t v) {
  if (v < 2) return false;
  for (uint32_t d = 2; uint64_t(d) * d <= v; ++d)
    if (v % d == 0) return false;
  return true;
}

uint64_t Power(uint64_t base, int exponent) {
  uint64_t r = 1;
  for (int k = 0; k < exponent; ++k) r *= base;
  return r;
}

class OrthogonalSampler final : public Sampler {
 public:
  OrthogonalSampler(uint32_t p, int strength, bool jitter)
      : Sampler(SamplerKind::kOrthogonal, int(Power(p, strength)), 2), p_(p), strength_(strength), jitter_(jitter) {}

  float Get1D(const PixelSample& s, uint32_t dim, Pcg32& rng) const override {
    const uint32_t n = uint32_t(sample_count());
    const uint32_t columns = strength_ == 2 ? p_ + 1 : p_;
    if (s.index >= n || dim >= columns) return rng.NextFloat();
    // The array's rows in a random order per pixel (one permutation for all its columns, so
    // the columns stay an orthogonal array of the same rows).
    const uint32_t row = PermuteIndex(s.index, n, DimensionKey(s.pixel_hash, 0, 1u));
    uint32_t stratum, sub_stratum, subdivisions;
    if (strength_ == 2) {
      Bose(row, dim, &stratum, &sub_stratum);
      subdivisions = p_;
    } else {
      Bush(row, dim, &stratum, &sub_stratum);
      subdivisions = n / p_;
    }
    // Shuffle the strata of each column and the sub-strata within them.
    stratum = PermuteIndex(stratum, p_, DimensionKey(s.pixel_hash, dim, 2u));
    sub_stratum = PermuteIndex(sub_stratum, subdivisions, DimensionKey(s.pixel_hash, dim, 3u));
    const float j = jitter_ ? rng.NextFloat() : 0.5f;
    return BelowOne((float(stratum) + (float(sub_stratum) + j) / float(subdivisions)) / float(p_));
  }

  Vec2 Get2D(const PixelSample& s, uint32_t dim, Pcg32& rng) const override {
    const float x = Get1D(s, dim, rng);
    const float y = Get1D(s, dim + 1, rng);
    return Vec2(x, y);
  }

 private:
  /// Bose (1938): row i = (a0, a1) in base p; column 0 is a0, column 1 is a1, column j ≥ 2 is
  /// a0 + (j − 1)·a1 mod p. Any two columns take every pair of values once. The sub-stratum
  /// is a neighbouring column's value, which with the column's own makes the row unique, so
  /// the p² rows fill the p² strata of the dimension once each.
  void Bose(uint32_t i, uint32_t j, uint32_t* stratum, uint32_t* sub_stratum) const {
    const uint32_t a0 = i / p_, a1 = i % p_;
    const auto column = [&](uint32_t c) -> uint32_t {
      if (c == 0) return a0;
      if (c == 1) return a1;
      return uint32_t((a0 + uint64_t(c - 1) * a1) % p_);
    };
    const uint32_t k = j == 0 ? 1 : j == 1 ? 0 : (j % 2 ? j - 1 : j + 1);
    *stratum = column(j);
    *sub_stratum = column(k % (p_ + 1));
  }

  /// Bush (1952): row i's t digits in base p are the coefficients of a polynomial of degree
  /// below t; column j is its value at j, mod p. Any t columns take every t-tuple once. The
  /// sub-stratum is the row's remaining digits, i / p.
  void Bush(uint32_t i, uint32_t j, uint32_t* stratum, uint32_t* sub_stratum) const {
    uint64_t value = 0, power = 1;
    for (int l = 0, rest = int(i); l < strength_; ++l, rest /= int(p_)) {
      value = (value + uint64_t(rest % int(p_)) * power) % p_;
      power = power * j % p_;
    }
    *stratum = uint32_t(value);
    *sub_stratum = i / p_;
  }

  uint32_t p_;
  int strength_;
  bool jitter_;
};

}  // namespace

std::unique_ptr<Sampler> MakeOrthogonalSampler(int sample_count, int strength, bool jitter) {
  if (strength < 2 || strength > 8) throw Error("orthogonal sampler: strength must be between 2 and 8, got " + std::to_string(strength));
  uint32_t p = 2;
  while (Power(p, strength) < uint64_t(sample_count) || !IsPrime(p)) ++p;
  if (Power(p, strength) > (uint64_t(1) << 30))
    throw Error("orthogonal sampler: " + std::to_string(sample_count) + " samples at strength " +
                std::to_string(strength) + " need more than 2^30 samples per pixel");
  return std::make_unique<OrthogonalSampler>(p, strength, jitter);
}

}  // namespace lanes
