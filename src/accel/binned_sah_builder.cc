#include "accel/binned_sah_builder.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <utility>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_reduce.h>
#include <oneapi/tbb/task_group.h>

#include "core/error.h"

namespace lanes {
namespace {

// Chunk size for the flat parallel loops (iota, root bounds, binning): big enough that a
// chunk's work dwarfs the task overhead, small enough to balance two to sixteen threads.
constexpr size_t kParallelGrain = 16 * 1024;
// Subtrees with more nodes than this are compacted as parallel tasks.
constexpr uint32_t kCompactTaskNodes = 8 * 1024;

// Half surface area in double: the SAH multiplies it by primitive counts, which overflows
// float for scenes with coordinates near 1e30 long before the areas themselves do.
double HalfAreaD(const BBox& b) {
  if (b.Empty()) return 0.0;
  double ex = double(b.max.x) - double(b.min.x);
  double ey = double(b.max.y) - double(b.min.y);
  double ez = double(b.max.z) - double(b.min.z);
  return ex * ey + ey * ez + ez * ex;
}

// Levels a subtree of n primitives needs at least before leaves fit max_leaf: the depth
// guard below keeps this many levels in reserve.
int LevelsNeeded(uint64_t n, uint64_t max_leaf) {
  uint64_t leaves = (n + max_leaf - 1) / max_leaf;
  return leaves <= 1 ? 0 : 64 - std::countl_zero(leaves - 1);
}

float Axis(const Vec3& v, int axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }

// Maps a centroid to its bin. Binning and partitioning both go through here, so a primitive
// is counted in the same bin that later decides its side.
struct BinMapping {
  int axis = 0;
  float origin = 0.0f;
  float scale = 0.0f;
  int last = 0;  // bin_count - 1

  int operator()(const Vec3& c) const {
    // c >= origin, so the product is in [0, bin_count * (1 + eps)] and never NaN.
    int b = static_cast<int>((Axis(c, axis) - origin) * scale);
    return std::min(b, last);
  }
};

// A bin's bounds as plain floats. Trivially constructible, so a node's bin array costs nothing
// until cleared, and only the bins in use are: clearing all kMaxBins BBoxes per node was a
// large share of the build for the many small nodes near the leaves.
struct Bin {
  float lo[3];
  float hi[3];
  uint32_t count;

  void Clear() {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::numeric_limits<float>::infinity();
      hi[a] = -std::numeric_limits<float>::infinity();
    }
    count = 0;
  }
  void Add(const BBox& b) {
    lo[0] = std::min(lo[0], b.min.x); lo[1] = std::min(lo[1], b.min.y);
    lo[2] = std::min(lo[2], b.min.z);
    hi[0] = std::max(hi[0], b.max.x); hi[1] = std::max(hi[1], b.max.y);
    hi[2] = std::max(hi[2], b.max.z);
    ++count;
  }
  void Merge(const Bin& o) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], o.lo[a]);
      hi[a] = std::max(hi[a], o.hi[a]);
    }
    count += o.count;
  }
  BBox Box() const { return {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}}; }
  double HalfArea() const {
    if (lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2]) return 0.0;
    const double ex = double(hi[0]) - lo[0], ey = double(hi[1]) - lo[1],
                 ez = double(hi[2]) - lo[2];
    return ex * ey + ey * ez + ez * ex;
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
  int bin = -1;  // primitives in bins [0, bin] go left
  double cost = std::numeric_limits<double>::infinity();  // sum of area * count, both sides
  BBox left_box, right_box;
  uint32_t left_count = 0;
};

struct SubtreeInfo {
  uint32_t nodes = 0;
  int depth = 0;
};

struct Bounds2 {
  BBox box;       // union of the primitive boxes
  BBox centroid;  // bounds of the centroids
};

class Builder {
 public:
  Builder(std::span<const BBox> boxes, std::span<const Vec3> centroids,
          const BinnedSahConfig& config, uint32_t* prims, Bvh2Node* pool, uint32_t* left_sizes)
      : boxes_(boxes),
        centroids_(centroids),
        config_(config),
        prims_(prims),
        pool_(pool),
        left_sizes_(left_sizes) {}

  // Builds the subtree over prims_[begin, end) into node slots [slot, slot + 2 n - 1): a
  // binary tree over n primitives has at most 2 n - 1 nodes, so the left child over
  // [begin, mid) gets [slot + 1, slot + 2 (mid - begin)) and the right child the rest. For
  // the root (slot 0) that is the [2 b, 2 e - 1) ownership rule. Siblings never share a slot
  // and no atomic node counter is needed, which makes the tree thread-count independent.
  SubtreeInfo Build(uint32_t slot, uint32_t begin, uint32_t end, const Bounds2& bounds,
                    int depth) {
    const uint32_t n = end - begin;
    Bvh2Node& node = pool_[slot];
    node.SetBounds(bounds.box);
    if (n == 1 || (n <= config_.max_leaf_size && depth >= config_.max_depth)) {
      return MakeLeaf(node, begin, n, depth);
    }

    // Keep enough levels in reserve for halving splits to reach max_leaf_size before
    // max_depth: SAH splits can peel off one primitive at a time (e.g. exponentially spaced
    // input), so without this an adversarial scene could exceed any fixed depth.
    const bool depth_guard =
        depth + LevelsNeeded(n, config_.max_leaf_size) >= config_.max_depth;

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
        const double area = HalfAreaD(bounds.box);
        const double leaf_cost = config_.intersection_cost * double(n) * area;
        const double split_cost =
            config_.traversal_cost * area + config_.intersection_cost * sah.cost;
        if (n <= config_.max_leaf_size && !(split_cost < leaf_cost)) {
          return MakeLeaf(node, begin, n, depth);
        }
        mid = Partition(begin, end, mapping, sah.bin, &left.centroid, &right.centroid);
        LANES_CHECK(mid - begin == sah.left_count);
        left.box = sah.left_box;
        right.box = sah.right_box;
        split = true;
      } else if (n <= config_.max_leaf_size) {
        return MakeLeaf(node, begin, n, depth);
      }
    }
    if (!split) {
      mid = MedianSplit(begin, end, bounds.centroid, &left, &right);
    }

    const uint32_t right_slot = slot + 2 * (mid - begin);
    node.offset = right_slot;  // until Compact() renumbers it
    node.count = 0;
    SubtreeInfo l, r;
    if (n > config_.task_threshold) {
      tbb::task_group group;
      group.run([&] { l = Build(slot + 1, begin, mid, left, depth + 1); });
      r = Build(right_slot, mid, end, right, depth + 1);
      group.wait();
    } else {
      l = Build(slot + 1, begin, mid, left, depth + 1);
      r = Build(right_slot, mid, end, right, depth + 1);
    }
    left_sizes_[slot] = l.nodes;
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
  static bool MakeMapping(const BBox& centroid_bounds, int bin_count, BinMapping* mapping) {
    const int axis = centroid_bounds.LongestAxis();
    const float lo = Axis(centroid_bounds.min, axis);
    const float extent = Axis(centroid_bounds.max, axis) - lo;
    const float scale = float(bin_count) / extent;
    if (!(extent > 0.0f) || !std::isfinite(extent) || !std::isfinite(scale)) return false;
    *mapping = {axis, lo, scale, bin_count - 1};
    return true;
  }

  void BinRange(uint32_t begin, uint32_t end, const BinMapping& mapping, Bin* bins) const {
    for (uint32_t i = begin; i < end; ++i) {
      const uint32_t p = prims_[i];
      bins[mapping(centroids_[p])].Add(boxes_[p]);
    }
  }

  // Bins [begin, end) and sweeps the bin boundaries for the cheapest split. Min/max and
  // integer counts are exact in any order, so parallel binning gives the same bins as serial.
  bool FindSahSplit(uint32_t begin, uint32_t end, const BinMapping& mapping,
                    SahSplit* best) const {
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

    // Right-to-left sweep: each boundary's right side, and its area * count.
    Bin right[BinnedSahConfig::kMaxBins];
    double right_cost[BinnedSahConfig::kMaxBins];
    Bin acc;
    acc.Clear();
    for (int i = bin_count - 1; i > 0; --i) {
      acc.Merge(set.bins[i]);
      right[i] = acc;
      right_cost[i] = acc.HalfArea() * double(acc.count);
    }
    const uint32_t total = end - begin;
    acc.Clear();
    for (int i = 0; i < bin_count - 1; ++i) {
      acc.Merge(set.bins[i]);
      if (acc.count == 0 || acc.count == total) continue;
      const double cost = acc.HalfArea() * double(acc.count) + right_cost[i + 1];
      // Strict <: the first (leftmost) of equal-cost splits wins, deterministically. NaN or
      // infinite costs (overflowing boxes) never win, leaving the median fallback.
      if (cost < best->cost) {
        best->bin = i;
        best->cost = cost;
        best->left_box = acc.Box();
        best->right_box = right[i + 1].Box();
        best->left_count = acc.count;
      }
    }
    return best->bin >= 0;
  }

  // Hoare-style in-place partition of prims_[begin, end): bins [0, split_bin] to the front.
  // Collects each side's centroid bounds on the way, which the bins do not track.
  uint32_t Partition(uint32_t begin, uint32_t end, const BinMapping& mapping, int split_bin,
                     BBox* left_centroids, BBox* right_centroids) const {
    uint32_t* lo = prims_ + begin;
    uint32_t* hi = prims_ + end;
    BBox lc, rc;
    while (true) {
      while (lo < hi && mapping(centroids_[*lo]) <= split_bin) lc.Extend(centroids_[*lo++]);
      while (lo < hi && mapping(centroids_[*(hi - 1)]) > split_bin) rc.Extend(centroids_[*--hi]);
      if (lo == hi) break;
      // *lo belongs right and *(hi - 1) left: swap them into place.
      std::swap(*lo, *(hi - 1));
      lc.Extend(centroids_[*lo++]);
      rc.Extend(centroids_[*--hi]);
    }
    *left_centroids = lc;
    *right_centroids = rc;
    return uint32_t(lo - prims_);
  }

  // Object median along the longest centroid axis (ties broken by primitive index, so the
  // result is fully determined), or the middle of the range when all centroids coincide.
  // Used when SAH finds no usable split and when the depth guard demands halving.
  uint32_t MedianSplit(uint32_t begin, uint32_t end, const BBox& centroid_bounds,
                       Bounds2* left, Bounds2* right) const {
    const uint32_t mid = begin + (end - begin) / 2;
    const int axis = centroid_bounds.LongestAxis();
    if (Axis(centroid_bounds.max, axis) > Axis(centroid_bounds.min, axis)) {
      std::nth_element(prims_ + begin, prims_ + mid, prims_ + end,
                       [this, axis](uint32_t a, uint32_t b) {
                         const float ca = Axis(centroids_[a], axis);
                         const float cb = Axis(centroids_[b], axis);
                         return ca < cb || (ca == cb && a < b);
                       });
    }
    *left = RangeBounds(begin, mid);
    *right = RangeBounds(mid, end);
    return mid;
  }

  Bounds2 RangeBounds(uint32_t begin, uint32_t end) const {
    Bounds2 b;
    for (uint32_t i = begin; i < end; ++i) {
      b.box.Extend(boxes_[prims_[i]]);
      b.centroid.Extend(centroids_[prims_[i]]);
    }
    return b;
  }

  std::span<const BBox> boxes_;
  std::span<const Vec3> centroids_;
  const BinnedSahConfig& config_;
  uint32_t* prims_;
  Bvh2Node* pool_;
  uint32_t* left_sizes_;
};

// Copies the slot-addressed tree into a dense depth-first array. Slot order is already
// depth-first (left child right after its parent, right subtree after the left one's slots),
// so this only closes the gaps and renumbers right-child offsets.
void Compact(const Bvh2Node* pool, const uint32_t* left_sizes, Bvh2Node* dense, uint32_t slot,
             uint32_t dst, uint32_t subtree_nodes) {
  while (true) {
    Bvh2Node node = pool[slot];
    if (node.IsLeaf()) {
      dense[dst] = node;
      return;
    }
    const uint32_t left_nodes = left_sizes[slot];
    const uint32_t right_slot = node.offset;
    const uint32_t right_dst = dst + 1 + left_nodes;
    const uint32_t right_nodes = subtree_nodes - 1 - left_nodes;
    node.offset = right_dst;
    dense[dst] = node;
    if (subtree_nodes > kCompactTaskNodes) {
      tbb::task_group group;
      group.run([=] { Compact(pool, left_sizes, dense, slot + 1, dst + 1, left_nodes); });
      Compact(pool, left_sizes, dense, right_slot, right_dst, right_nodes);
      group.wait();
      return;
    }
    Compact(pool, left_sizes, dense, slot + 1, dst + 1, left_nodes);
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
  LANES_CHECK(config.max_leaf_size >= 1);
  LANES_CHECK(config.max_depth >= 0 && config.max_depth <= kBvhMaxDepth);
  // 2n - 1 slots must be addressable by uint32_t.
  LANES_CHECK(boxes.size() < (size_t{1} << 31));
  Bvh2 bvh;
  const uint32_t n = uint32_t(boxes.size());
  if (n == 0) return bvh;

  bvh.prim_indices.resize(n);
  uint32_t* prims = bvh.prim_indices.data();
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n, kParallelGrain),
                    [&](const tbb::blocked_range<uint32_t>& r) {
                      for (uint32_t i = r.begin(); i < r.end(); ++i) prims[i] = i;
                    });
  Bounds2 root = tbb::parallel_reduce(
      tbb::blocked_range<uint32_t>(0, n, kParallelGrain), Bounds2{},
      [&](const tbb::blocked_range<uint32_t>& r, Bounds2 acc) {
        for (uint32_t i = r.begin(); i < r.end(); ++i) {
          acc.box.Extend(boxes[i]);
          acc.centroid.Extend(centroids[i]);
        }
        return acc;
      },
      [](Bounds2 a, const Bounds2& b) {
        a.box.Extend(b.box);
        a.centroid.Extend(b.centroid);
        return a;
      });

  // Uninitialised: Build() writes every slot it uses, and only those are read.
  TreeVector<Bvh2Node> pool(2 * size_t(n) - 1);
  TreeVector<uint32_t> left_sizes(2 * size_t(n) - 1);
  Builder builder(boxes, centroids, config, prims, pool.data(), left_sizes.data());
  const SubtreeInfo info = builder.Build(0, 0, n, root, 0);
  LANES_CHECK(info.depth <= config.max_depth);

  bvh.nodes.resize(info.nodes);
  Compact(pool.data(), left_sizes.data(), bvh.nodes.data(), 0, 0, info.nodes);
  bvh.max_depth = info.depth;
  return bvh;
}

}  // namespace lanes
