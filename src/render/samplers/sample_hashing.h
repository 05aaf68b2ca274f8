#pragma once
// The hashed building blocks the samplers share: permutations of [0, n) picked by a seed,
// Owen scrambling, the first two dimensions of Sobol's sequence, and bits to floats.

#include <algorithm>
#include <bit>
#include <cstdint>

#include "core/rng.h"

namespace lanes::sampling {

/// A well-mixed 32-bit hash of a 64-bit key (SplitMix64's finaliser, folded).
inline uint32_t Hash32(uint64_t key) {
  const uint64_t h = MixBits(key);
  return uint32_t(h ^ (h >> 32));
}

/// The key of dimension `dim` of a sequence keyed by `sequence` (a pixel hash or a seed), so
/// that every dimension's permutation and scramble are independent of every other's; `salt`
/// tells apart the several keys one dimension needs. Well mixed in all 64 bits.
inline uint64_t DimensionKey(uint64_t sequence, uint32_t dim, uint32_t salt) {
  return MixBits(sequence ^ (uint64_t(dim) << 32 | salt));
}

/// The element at i of a permutation of [0, n) chosen by `key` (well mixed, as DimensionKey
/// gives): Kensler 2013, "Correlated Multi-Jittered Sampling": an invertible hash on the next
/// power of two, cycle-walked until it lands below n, so every i < n gets a distinct value
/// without storing the permutation.
inline uint32_t PermuteIndex(uint32_t i, uint32_t n, uint64_t key) {
  if (n <= 1) return 0;
  const int bits = std::bit_width(n - 1);
  const uint32_t mask = uint32_t((uint64_t(1) << bits) - 1);
  const int shift = (bits + 1) / 2;
  const uint32_t s0 = uint32_t(key), s1 = uint32_t(key >> 32), s2 = s0 ^ std::rotl(s1, 16);
  do {
    // Each step is a bijection of [0, mask]: xor and add of a constant, multiplication by an
    // odd number modulo 2^bits, and an xor with the value's own high bits shifted down.
    i = ((i ^ s0) * 0x9e3779b1u) & mask;
    i ^= i >> shift;
    i = ((i + s1) * 0x85ebca77u) & mask;
    i ^= i >> shift;
    i = ((i ^ s2) * 0xc2b2ae3du) & mask;
    i ^= i >> shift;
  } while (i >= n);
  return i;
}

inline uint32_t ReverseBits32(uint32_t v) {
  v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
  v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
  v = ((v >> 4) & 0x0f0f0f0fu) | ((v & 0x0f0f0f0fu) << 4);
  v = ((v >> 8) & 0x00ff00ffu) | ((v & 0x00ff00ffu) << 8);
  return (v >> 16) | (v << 16);
}

/// Dimension 0 of Sobol's sequence (van der Corput's radical inverse in base 2) as 32 bits,
/// the first digit in the top bit.
inline uint32_t Sobol0Bits(uint32_t i) { return ReverseBits32(i); }

/// Dimension 1 of Sobol's sequence as 32 bits: its generator matrix is Pascal's triangle mod 2,
/// column k+1 = column k xor (column k >> 1), column 0 the top bit. With dimension 0 it makes
/// a (0,2)-sequence (Kollig and Keller 2002, "Efficient Multidimensional Sampling").
inline uint32_t Sobol1Bits(uint32_t i) {
  uint32_t out = 0;
  for (uint32_t column = 0x80000000u; i != 0; i >>= 1, column ^= column >> 1)
    if (i & 1u) out ^= column;
  return out;
}

/// Owen's nested uniform scrambling of 32 digits in base 2, by hashing (Burley 2020, "Practical
/// Hash-based Owen Scrambling", after Laine and Karras 2011): in bit-reversed order each step
/// changes a digit only as a function of the digits before it, so every elementary interval
/// keeps its count and a (t,m,s)-net stays one.
inline uint32_t OwenScramble(uint32_t v, uint32_t seed) {
  v = ReverseBits32(v);
  v += seed;
  v ^= v * 0x6c50b47cu;
  v ^= v * 0xb82f1e52u;
  v ^= v * 0xc7afe638u;
  v ^= v * 0x8d22f6e6u;
  return ReverseBits32(v);
}

/// A 1D draw stratified into n strata (Mitsuba's stratified and multijitter samplers): sample
/// `index` of a pixel's n takes stratum PermuteIndex(index, n, key), at a jittered place in it
/// (its centre without jitter); past the pattern (index ≥ n) a plain PCG32 float.
inline float Stratified1D(uint32_t index, uint32_t n, uint64_t key, bool jitter, Pcg32& rng) {
  if (index >= n) return rng.NextFloat();
  const uint32_t stratum = PermuteIndex(index, n, key);
  const float j = jitter ? rng.NextFloat() : 0.5f;
  return std::min((float(stratum) + j) / float(n), 0x1.fffffep-1f);
}

/// 32 bits as a float in [0, 1): the top 24 (exact, never 1).
inline float BitsToUnit(uint32_t v) { return float(v >> 8) * 0x1.0p-24f; }

/// Below 1: a stratum's end can round up to 1 in float arithmetic.
inline float BelowOne(float v) { return std::min(v, 0x1.fffffep-1f); }

}  // namespace lanes::sampling
