#pragma once
// The binned SAH builder's box and bin arithmetic (Wald 2007, "On fast construction of
// SAH-based bounding volume hierarchies"): boxes in SSE-sized vector-extension registers,
// the mapping of centroids to bins, bins and the best split found over them. Private to
// src/accel (binned_sah_builder.cc).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include "accel/binned_sah_builder.h"
#include "core/bbox.h"
#include "core/vec.h"

namespace lanes::sah_detail {

// Four float lanes as a GCC/Clang vector extension: one SSE (or NEON) register, without
// intrinsics or per-target code. Lanes 0-2 hold x, y, z; lane 3 holds whatever the load put
// there and is never read. Box arithmetic in the hot loops is one min and one max per box.
typedef float F4 __attribute__((vector_size(16)));
typedef double D2 __attribute__((vector_size(16)));

// Same NaN behaviour as minps/maxps, which is what GCC and Clang turn these into.
inline F4 Min4(F4 a, F4 b) { return a < b ? a : b; }
inline F4 Max4(F4 a, F4 b) { return a > b ? a : b; }

static_assert(BinnedSahConfig::kMaxBins <= 256, "bins are noted in a byte");
static_assert(sizeof(BBox) == 24 && offsetof(BBox, max) == 12, "BBox must be 6 packed floats");
static_assert(sizeof(Vec3) == 12, "Vec3 must be 3 packed floats");

// (min.x, min.y, min.z, max.x): the first 16 of the box's 24 bytes.
inline F4 LoadLo(const BBox& b) {
  F4 r;
  std::memcpy(&r, &b, 16);
  return r;
}
// (max.x, max.y, max.z, min.z): the last 16 bytes, rotated.
inline F4 LoadHi(const BBox& b) {
  F4 r;
  std::memcpy(&r, reinterpret_cast<const char*>(&b) + 8, 16);
  return __builtin_shufflevector(r, r, 1, 2, 3, 0);
}
// (x, y, z, 0) without reading past the 12 bytes (the last centroid ends its array).
inline F4 LoadVec3(const Vec3& v) {
  double xy;
  std::memcpy(&xy, &v, 8);
  F4 r = reinterpret_cast<F4>(D2{xy, 0.0});
  r[2] = v.z;
  return r;
}

constexpr float kInf = std::numeric_limits<float>::infinity();

// An axis-aligned box in two registers; empty when lo > hi.
struct Box4 {
  F4 lo, hi;

  static Box4 Empty() { return {F4{kInf, kInf, kInf, kInf}, F4{-kInf, -kInf, -kInf, -kInf}}; }
  void Extend(const Box4& o) {
    lo = Min4(lo, o.lo);
    hi = Max4(hi, o.hi);
  }
  void Extend(F4 p) {
    lo = Min4(lo, p);
    hi = Max4(hi, p);
  }
  BBox ToBBox() const { return {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}}; }
  int LongestAxis() const {
    const F4 e = hi - lo;
    return (e[0] >= e[1] && e[0] >= e[2]) ? 0 : (e[1] >= e[2] ? 1 : 2);
  }
  // In double: the SAH multiplies areas by primitive counts, which overflows float for
  // coordinates near 1e30 long before the areas themselves do.
  double HalfArea() const {
    if (lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2]) return 0.0;
    const double ex = double(hi[0]) - lo[0], ey = double(hi[1]) - lo[1], ez = double(hi[2]) - lo[2];
    return ex * ey + ey * ez + ez * ex;
  }
};

// Maps a centroid coordinate to its bin. Binning and partitioning both go through here, so a
// primitive is counted in the same bin that later decides its side.
struct BinMapping {
  int axis = 0;
  float origin = 0.0f;
  float scale = 0.0f;
  int last = 0;  // bin_count - 1

  int operator()(float c) const {
    // c >= origin, so the product is in [0, bin_count * (1 + eps)] and never NaN.
    const int b = static_cast<int>((c - origin) * scale);
    return b < last ? b : last;
  }
};

// One bin: the union of its primitives' boxes, the bounds of their centroids (which become
// the children's centroid bounds, so partitioning only moves indices) and a count.
// Trivially constructible, so a node's bin array costs nothing until the bins in use are
// cleared: clearing all kMaxBins per node was a large share of the build for the many small
// nodes near the leaves.
struct Bin {
  Box4 box;
  Box4 centroid;
  uint32_t count;

  void Clear() {
    box = Box4::Empty();
    centroid = Box4::Empty();
    count = 0;
  }
  void Add(const BBox& b, F4 c) {
    box.lo = Min4(box.lo, LoadLo(b));
    box.hi = Max4(box.hi, LoadHi(b));
    centroid.Extend(c);
    ++count;
  }
  void Merge(const Bin& o) {
    box.Extend(o.box);
    centroid.Extend(o.centroid);
    count += o.count;
  }
};

struct BinSet {
  int size;
  Bin bins[BinnedSahConfig::kMaxBins];

  explicit BinSet(int n) : size(n) {
    for (int i = 0; i < n; ++i) bins[i].Clear();
  }
};

struct SahSplit {
  int bin = -1;                                           // primitives in bins [0, bin] go left
  double cost = std::numeric_limits<double>::infinity();  // sum of area * count, both sides
  Bin left, right;
};

// What a node's build needs to know about its primitives.
struct Bounds2 {
  Box4 box;       // union of the primitive boxes
  Box4 centroid;  // bounds of the centroids

  static Bounds2 Empty() { return {Box4::Empty(), Box4::Empty()}; }
  void Add(const BBox& b, const Vec3& c) {
    box.lo = Min4(box.lo, LoadLo(b));
    box.hi = Max4(box.hi, LoadHi(b));
    centroid.Extend(LoadVec3(c));
  }
  void Merge(const Bounds2& o) {
    box.Extend(o.box);
    centroid.Extend(o.centroid);
  }
};

}  // namespace lanes::sah_detail
