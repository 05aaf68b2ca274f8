#include "accel/binned_sah_builder.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_reduce.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

#include "core/error.h"

namespace lanes {
namespace {

// Chunk size for the flat parallel loops (setup, binning): big enough that a chunk's
// work dwarfs the task overhead, small enough to balance two to sixteen threads.
constexpr uint32_t kParallelGrain = 16 * 1024;
// How far ahead the loops that reach boxes and centroids through the index array prefetch
// them: enough primitives to cover a cache miss.
constexpr uint32_t kPrefetchAhead = 16;
// Independent bin arrays the binning loop spreads primitives over, and the node size from
// which that pays for clearing and merging the extra arrays.
constexpr int kBinCopies = 4;
constexpr uint32_t kBinCopiesFrom = 128;
// Subtrees with more nodes than this are compacted as parallel tasks.
constexpr uint32_t kCompactTaskNodes = 8 * 1024;
// While building, an interior node above the task threshold has this flag plus its left
// subtree's node count in its count (which Compact() needs). Interior nodes below it are
// already in their final form (count 0, offset the right child's slot), leaves hold their
// primitive count.
constexpr uint32_t kInteriorFlag = 0x80000000u;

// Levels a subtree of n primitives needs at least before leaves fit max_leaf: the depth
// guard below keeps this many levels in reserve.
int LevelsNeeded(uint64_t n, uint64_t max_leaf) {
  const uint64_t leaves = (n + max_leaf - 1) / max_leaf;
  return leaves <= 1 ? 0 : 64 - std::countl_zero(leaves - 1);
}

// Runs f(std::integral_constant<int, axis>) so the hot loops index the split axis at compile
// time instead of branching per primitive.
template <typename F>
decltype(auto) WithAxis(int axis, F&& f) {
  switch (axis) {
    case 0:
      return f(std::integral_constant<int, 0>{});
    case 1:
      return f(std::integral_constant<int, 1>{});
    default:
      return f(std::integral_constant<int, 2>{});
  }
}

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

struct SubtreeInfo {
  uint32_t nodes = 0;
  int depth = 0;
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

class Builder {
 public:
  Builder(std::span<const BBox> boxes, std::span<const Vec3> centroids,
          const BinnedSahConfig& config, uint32_t* prims, uint8_t* bin_of, Bvh2Node* pool)
      : boxes_(boxes),
        centroids_(centroids),
        config_(config),
        prims_(prims),
        bin_of_(bin_of),
        pool_(pool) {}

  // Builds the subtree over prims_[begin, end) into node slots [slot, slot + 2 n - 1): a
  // binary tree over n primitives has at most 2 n - 1 nodes, so the left child over
  // [begin, mid) gets [slot + 1, slot + 2 (mid - begin)) and the right child the rest. For
  // the root (slot 0) that is the [2 b, 2 e - 1) ownership rule. Siblings never share a slot
  // and no atomic node counter is needed, which makes the tree thread-count independent.
  // Where the children are built one after the other (no tasks), the right one starts right
  // after the left one's nodes instead: such a subtree is dense and depth-first in its slots
  // already, and Compact() moves it as one block.
  SubtreeInfo Build(uint32_t slot, uint32_t begin, uint32_t end, const Bounds2& bounds, int depth) {
    const uint32_t n = end - begin;
    Bvh2Node& node = pool_[slot];
    node.SetBounds(bounds.box.ToBBox());
    // The depth bound is what keeps traversal stacks from overflowing, so it wins over the
    // leaf size (which only gives way for more than max_leaf_size * 2^max_depth primitives).
    if (n == 1 || n <= config_.leaf_threshold || depth >= config_.max_depth) {
      return MakeLeaf(node, begin, n, depth);
    }

    // Keep enough levels in reserve for halving splits to reach max_leaf_size before
    // max_depth: SAH splits can peel off one primitive at a time (e.g. exponentially spaced
    // input), so without this an adversarial scene could exceed any fixed depth.
    const bool depth_guard = depth + LevelsNeeded(n, config_.max_leaf_size) >= config_.max_depth;

    uint32_t mid = begin;
    Bounds2 left, right;
    bool split = false;
    if (!depth_guard) {
      BinMapping mapping;
      SahSplit sah;
      // No more bins than primitives: the sweep then costs no more than the binning.
      const int bin_count = int(std::min<uint32_t>(n, uint32_t(config_.bin_count)));
      if (MakeMapping(bounds.centroid, bin_count, &mapping) &&
          FindSahSplit(begin, end, mapping, &sah)) {
        const double area = bounds.box.HalfArea();
        const double leaf_cost = config_.intersection_cost * double(n) * area;
        const double split_cost =
            config_.traversal_cost * area + config_.intersection_cost * sah.cost;
        if (n <= config_.max_leaf_size && !(split_cost < leaf_cost)) {
          return MakeLeaf(node, begin, n, depth);
        }
        mid = Partition(begin, end, sah.bin);
        LANES_CHECK(mid - begin == sah.left.count);
        left = {sah.left.box, sah.left.centroid};
        right = {sah.right.box, sah.right.centroid};
        split = true;
      } else if (n <= config_.max_leaf_size) {
        return MakeLeaf(node, begin, n, depth);
      }
    }
    if (!split) {
      mid = MedianSplit(begin, end, bounds.centroid, &left, &right);
    }

    SubtreeInfo l, r;
    if (n > config_.task_threshold) {
      const uint32_t right_slot = slot + 2 * (mid - begin);
      tbb::task_group group;
      group.run([&] { l = Build(slot + 1, begin, mid, left, depth + 1); });
      r = Build(right_slot, mid, end, right, depth + 1);
      group.wait();
      node.offset = right_slot;  // until Compact() renumbers it
      node.count = kInteriorFlag | l.nodes;
    } else {
      l = Build(slot + 1, begin, mid, left, depth + 1);
      const uint32_t right_slot = slot + 1 + l.nodes;
      r = Build(right_slot, mid, end, right, depth + 1);
      node.offset = right_slot;  // Compact() shifts it with its block
      node.count = 0;
    }
    return {1 + l.nodes + r.nodes, std::max(l.depth, r.depth)};
  }

 private:
  static SubtreeInfo MakeLeaf(Bvh2Node& node, uint32_t begin, uint32_t n, int depth) {
    node.offset = begin;
    node.count = n;
    return {1, depth};
  }

  // False when the centroids cannot be binned: all coincide, or their extent is so large
  // (overflow) or so small (denormal, scale overflows) that the mapping is not finite.
  static bool MakeMapping(const Box4& centroid_bounds, int bin_count, BinMapping* mapping) {
    const int axis = centroid_bounds.LongestAxis();
    const float lo = centroid_bounds.lo[axis];
    const float extent = centroid_bounds.hi[axis] - lo;
    const float scale = float(bin_count) / extent;
    if (!(extent > 0.0f) || !std::isfinite(extent) || !std::isfinite(scale)) return false;
    *mapping = {axis, lo, scale, bin_count - 1};
    return true;
  }

  // Adds primitive prims_[i] to its bin and notes the bin for Partition(), prefetching the
  // one kPrefetchAhead behind it.
  template <int kAxis>
  void BinOne(uint32_t i, uint32_t end, const BinMapping& mapping, Bin* bins) const {
    if (i + kPrefetchAhead < end) {
      const uint32_t q = prims_[i + kPrefetchAhead];
      __builtin_prefetch(&boxes_[q]);
      __builtin_prefetch(&centroids_[q]);
    }
    const uint32_t p = prims_[i];
    const F4 c = LoadVec3(centroids_[p]);
    const int bin = mapping(c[kAxis]);
    bin_of_[i] = uint8_t(bin);
    bins[bin].Add(boxes_[p], c);
  }

  // Neighbouring primitives mostly fall into the same bin (meshes come in scan order and
  // partitioning keeps it), and each update of a bin waits for the previous one's store. Over
  // kBinCopies bin arrays, primitive by primitive in turn, those chains run side by side; the
  // copies are merged after (exactly: min, max and counts do not depend on order).
  template <int kAxis>
  void BinRange(uint32_t begin, uint32_t end, const BinMapping& mapping, Bin* bins) const {
    if (end - begin < kBinCopiesFrom) {
      for (uint32_t i = begin; i < end; ++i) BinOne<kAxis>(i, end, mapping, bins);
      return;
    }
    const int bin_count = mapping.last + 1;
    Bin extra[kBinCopies - 1][BinnedSahConfig::kMaxBins];
    for (auto& copy : extra)
      for (int b = 0; b < bin_count; ++b) copy[b].Clear();
    uint32_t i = begin;
    for (; i + kBinCopies <= end; i += kBinCopies) {
      BinOne<kAxis>(i, end, mapping, bins);
      for (int k = 1; k < kBinCopies; ++k) BinOne<kAxis>(i + k, end, mapping, extra[k - 1]);
    }
    for (; i < end; ++i) BinOne<kAxis>(i, end, mapping, bins);
    for (const auto& copy : extra)
      for (int b = 0; b < bin_count; ++b) bins[b].Merge(copy[b]);
  }
  void BinRange(uint32_t begin, uint32_t end, const BinMapping& mapping, Bin* bins) const {
    WithAxis(mapping.axis, [&](auto axis) { BinRange<axis()>(begin, end, mapping, bins); });
  }

  // Bins [begin, end) and sweeps the bin boundaries for the cheapest split. Min/max and
  // integer counts are exact in any order, so parallel binning gives the same bins as serial.
  bool FindSahSplit(uint32_t begin, uint32_t end, const BinMapping& mapping, SahSplit* best) const {
    const int bin_count = mapping.last + 1;
    BinSet set(bin_count);
    if (end - begin > config_.parallel_binning_threshold) {
      set = tbb::parallel_reduce(
          tbb::blocked_range<uint32_t>(begin, end, kParallelGrain), set,
          [&](const tbb::blocked_range<uint32_t>& r, BinSet acc) {
            BinRange(r.begin(), r.end(), mapping, acc.bins);
            return acc;
          },
          [](BinSet a, const BinSet& b) {
            for (int i = 0; i < a.size; ++i) a.bins[i].Merge(b.bins[i]);
            return a;
          });
    } else {
      BinRange(begin, end, mapping, set.bins);
    }

    // Right-to-left sweep: area * count of everything right of each boundary.
    double right_cost[BinnedSahConfig::kMaxBins];
    Box4 acc = Box4::Empty();
    uint32_t count = 0;
    for (int i = bin_count - 1; i > 0; --i) {
      acc.Extend(set.bins[i].box);
      count += set.bins[i].count;
      right_cost[i] = acc.HalfArea() * double(count);
    }
    const uint32_t total = end - begin;
    uint32_t best_imbalance = total;
    acc = Box4::Empty();
    count = 0;
    for (int i = 0; i < bin_count - 1; ++i) {
      acc.Extend(set.bins[i].box);
      count += set.bins[i].count;
      if (count == 0 || count == total) continue;
      const double cost = acc.HalfArea() * double(count) + right_cost[i + 1];
      // Of equal costs the more balanced split wins (zero-area input, e.g. triangles on a
      // line, makes every cost 0), then the leftmost. NaN or infinite costs (overflowing
      // boxes) never win, leaving the median fallback.
      const uint32_t imbalance = count > total - count ? 2 * count - total : total - 2 * count;
      if (cost < best->cost || (cost == best->cost && imbalance < best_imbalance)) {
        best->bin = i;
        best->cost = cost;
        best_imbalance = imbalance;
      }
    }
    if (best->bin < 0) return false;
    // Both sides of the winner only, not of every candidate.
    best->left.Clear();
    best->right.Clear();
    for (int i = 0; i < bin_count; ++i) {
      (i <= best->bin ? best->left : best->right).Merge(set.bins[i]);
    }
    return true;
  }

  // In-place partition of prims_[begin, end): bins [0, split_bin] to the front. Branch-free
  // Lomuto: every index is swapped with the first right-side one and the boundary moves by
  // the comparison's result. Below the top levels the side an index goes to is close to
  // random, and a mispredicted branch per index (Hoare's scans) cost a third of the build.
  // The side comes from the bin the binning noted per position (Lomuto reads each position
  // before it writes it), not from the centroid again: a byte read in order instead of a
  // gather and the mapping's arithmetic.
  uint32_t Partition(uint32_t begin, uint32_t end, int split_bin) const {
    uint32_t* store = prims_ + begin;
    for (uint32_t i = begin; i < end; ++i) {
      const uint32_t p = prims_[i];
      const bool left = bin_of_[i] <= split_bin;
      prims_[i] = *store;
      *store = p;
      store += left;
    }
    return uint32_t(store - prims_);
  }

  // Object median along the longest centroid axis (ties broken by primitive index, so the
  // result is fully determined), or the middle of the range when all centroids coincide.
  // Used when SAH finds no usable split and when the depth guard demands halving.
  uint32_t MedianSplit(uint32_t begin, uint32_t end, const Box4& centroid_bounds, Bounds2* left,
                       Bounds2* right) const {
    const uint32_t mid = begin + (end - begin) / 2;
    const int axis = centroid_bounds.LongestAxis();
    if (centroid_bounds.hi[axis] > centroid_bounds.lo[axis]) {
      std::nth_element(prims_ + begin, prims_ + mid, prims_ + end,
                       [this, axis](uint32_t a, uint32_t b) {
                         const float ca = centroids_[a][axis], cb = centroids_[b][axis];
                         return ca < cb || (ca == cb && a < b);
                       });
    }
    *left = RangeBounds(begin, mid);
    *right = RangeBounds(mid, end);
    return mid;
  }

  Bounds2 RangeBounds(uint32_t begin, uint32_t end) const {
    Bounds2 b = Bounds2::Empty();
    for (uint32_t i = begin; i < end; ++i) b.Add(boxes_[prims_[i]], centroids_[prims_[i]]);
    return b;
  }

  std::span<const BBox> boxes_;
  std::span<const Vec3> centroids_;
  const BinnedSahConfig& config_;
  uint32_t* prims_;   // the one shared index array, partitioned in place
  uint8_t* bin_of_;   // per position of prims_: the bin the last binning of it chose
  Bvh2Node* pool_;
};

// Copies the slot-addressed tree into a dense depth-first array. Slot order is already
// depth-first (left child right after its parent, right subtree after the left one's slots),
// so this only closes the gaps and renumbers right-child offsets.
void Compact(const Bvh2Node* pool, Bvh2Node* dense, uint32_t slot, uint32_t dst,
             uint32_t subtree_nodes) {
  while (true) {
    Bvh2Node node = pool[slot];
    if (!(node.count & kInteriorFlag)) {
      if (node.count > 0) {  // a leaf
        dense[dst] = node;
        return;
      }
      // A subtree built without tasks: already dense, only its offsets move.
      const uint32_t shift = dst - slot;  // modulo 2^32, like the sums it is added to
      for (uint32_t k = 0; k < subtree_nodes; ++k) {
        Bvh2Node d = pool[slot + k];
        if (d.count == 0) d.offset += shift;
        dense[dst + k] = d;
      }
      return;
    }
    const uint32_t left_nodes = node.count & ~kInteriorFlag;
    const uint32_t right_slot = node.offset;
    const uint32_t right_dst = dst + 1 + left_nodes;
    const uint32_t right_nodes = subtree_nodes - 1 - left_nodes;
    node.offset = right_dst;
    node.count = 0;
    dense[dst] = node;
    if (subtree_nodes > kCompactTaskNodes) {
      tbb::task_group group;
      group.run([=] { Compact(pool, dense, slot + 1, dst + 1, left_nodes); });
      Compact(pool, dense, right_slot, right_dst, right_nodes);
      group.wait();
      return;
    }
    Compact(pool, dense, slot + 1, dst + 1, left_nodes);
    slot = right_slot;
    dst = right_dst;
    subtree_nodes = right_nodes;
  }
}

}  // namespace

Bvh2 BuildBinnedSah(std::span<const BBox> boxes, std::span<const Vec3> centroids,
                    const BinnedSahConfig& config) {
  LANES_CHECK(boxes.size() == centroids.size());
  LANES_CHECK(config.bin_count >= 2 && config.bin_count <= BinnedSahConfig::kMaxBins);
  LANES_CHECK(config.max_leaf_size >= 1 && config.max_leaf_size < kInteriorFlag);
  LANES_CHECK(config.max_depth >= 0 && config.max_depth <= kBvhMaxDepth);
  // 2n - 1 slots must be addressable by uint32_t, and left subtree sizes fit under the flag.
  LANES_CHECK(boxes.size() < (size_t{1} << 30));
  Bvh2 bvh;
  const uint32_t n = uint32_t(boxes.size());
  if (n == 0) return bvh;

  bvh.prim_indices.resize(n);
  uint32_t* prims = bvh.prim_indices.data();
  const Bounds2 root = tbb::parallel_reduce(
      tbb::blocked_range<uint32_t>(0, n, kParallelGrain), Bounds2::Empty(),
      [&](const tbb::blocked_range<uint32_t>& r, Bounds2 acc) {
        for (uint32_t i = r.begin(); i < r.end(); ++i) {
          prims[i] = i;
          acc.Add(boxes[i], centroids[i]);
        }
        return acc;
      },
      [](Bounds2 a, const Bounds2& b) {
        a.Merge(b);
        return a;
      });

  // Uninitialised: Build() writes every slot it uses, and only those are read.
  TreeVector<Bvh2Node> pool(2 * size_t(n) - 1);
  TreeVector<uint8_t> bin_of(n);
  Builder builder(boxes, centroids, config, prims, bin_of.data(), pool.data());
  const SubtreeInfo info = builder.Build(0, 0, n, root, 0);
  LANES_CHECK(info.depth <= config.max_depth);
  bvh.max_depth = info.depth;

  bvh.nodes.resize(info.nodes);
  Compact(pool.data(), bvh.nodes.data(), 0, 0, info.nodes);
  return bvh;
}

}  // namespace lanes
