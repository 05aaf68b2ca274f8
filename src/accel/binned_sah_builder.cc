#include "accel/binned_sah_builder.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/concurrent_vector.h>
#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_reduce.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

#include "accel/bvh2_pool_internal.h"
#include "accel/sah_bins_internal.h"
#include "core/error.h"

namespace lanes {
namespace {

using namespace sah_detail;

// Chunk size for the flat parallel loops (setup, binning): big enough that a chunk's
// work dwarfs the task overhead, small enough to balance two to sixteen threads.
constexpr uint32_t kParallelGrain = 16 * 1024;
// How far ahead the loops that reach boxes and centroids through the index array prefetch
// them: enough primitives to cover a cache miss. Binning prefetches only for nodes above
// kPrefetchFrom primitives: smaller ones are mostly in cache from their parent's binning,
// and the extra index load and prefetches cost more than they save.
constexpr uint32_t kPrefetchAhead = 16;
constexpr uint32_t kPrefetchFrom = 16 * 1024;
// Independent bin arrays the binning loop spreads primitives over, and the node size from
// which that pays for clearing and merging the extra arrays.
constexpr int kBinCopies = 4;
constexpr uint32_t kBinCopiesFrom = 128;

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

  // Builds the subtree over prims_[begin, end) into the pool and says where its root went.
  // Every node is written once, to slots handed out in order from one counter, so the pool
  // is dense: a pool addressed by primitive ranges (2 n - 1 slots, sparsely written) cost a
  // zero-filled huge page for nearly every 2 MiB of it, an eighth of the build. Nodes above
  // the task threshold take a slot each and name their children through a TaskLink. Below
  // it a subtree is built serially into this thread's scratch array, depth-first from its
  // slot 0, and moved into the pool as one block once its size is known. Slots depend on
  // which task asks first, but Compact() lays the same tree out the same way whatever
  // the thread count.
  PlacedSubtree Build(uint32_t begin, uint32_t end, const Bounds2& bounds, int depth) {
    if (end - begin <= config_.task_threshold) return BuildBlock(begin, end, bounds, depth);
    const uint32_t slot = next_slot_.fetch_add(1, std::memory_order_relaxed);
    Bvh2Node& node = pool_[slot];
    node.SetBounds(bounds.box.ToBBox());
    uint32_t mid;
    Bounds2 left, right;
    if (!ChooseSplit(begin, end, bounds, depth, /*parallel=*/true, &mid, &left, &right)) {
      return {slot, MakeLeaf(node, begin, end - begin, depth)};
    }
    PlacedSubtree l, r;
    tbb::task_group group;
    group.run([&] { l = Build(begin, mid, left, depth + 1); });
    r = Build(mid, end, right, depth + 1);
    group.wait();
    node.offset = uint32_t(links_.push_back({l.slot, r.slot, l.info.nodes}) - links_.begin());
    node.count = kInteriorFlag;
    return {slot, {1 + l.info.nodes + r.info.nodes, std::max(l.info.depth, r.info.depth)}};
  }

  uint32_t SlotsUsed() const { return next_slot_.load(); }
  const tbb::concurrent_vector<TaskLink>& links() const { return links_; }

 private:
  // A subtree at or below the task threshold, built serially into scratch and then moved
  // into the pool with its right-child offsets shifted by where it lands.
  PlacedSubtree BuildBlock(uint32_t begin, uint32_t end, const Bounds2& bounds, int depth) {
    TreeVector<Bvh2Node>& scratch = scratch_.local();
    const size_t most_nodes = 2 * size_t(end - begin) - 1;
    if (scratch.size() < most_nodes) scratch.resize(most_nodes);
    const SubtreeInfo info = BuildSerial(scratch.data(), 0, begin, end, bounds, depth);
    const uint32_t base = next_slot_.fetch_add(info.nodes, std::memory_order_relaxed);
    MoveBlock(scratch.data(), info.nodes, base, pool_ + base);
    return {base, info};
  }

  // Depth-first into nodes[slot, ...): the left child right after its parent, the right one
  // after the left one's subtree. No TBB calls in here (binning included), so no other task
  // can run on this thread and reuse its scratch array meanwhile.
  SubtreeInfo BuildSerial(Bvh2Node* nodes, uint32_t slot, uint32_t begin, uint32_t end,
                          const Bounds2& bounds, int depth) {
    Bvh2Node& node = nodes[slot];
    node.SetBounds(bounds.box.ToBBox());
    uint32_t mid;
    Bounds2 left, right;
    if (!ChooseSplit(begin, end, bounds, depth, /*parallel=*/false, &mid, &left, &right)) {
      return MakeLeaf(node, begin, end - begin, depth);
    }
    const SubtreeInfo l = BuildSerial(nodes, slot + 1, begin, mid, left, depth + 1);
    const uint32_t right_slot = slot + 1 + l.nodes;
    const SubtreeInfo r = BuildSerial(nodes, right_slot, mid, end, right, depth + 1);
    node.offset = right_slot;
    node.count = 0;
    return {1 + l.nodes + r.nodes, std::max(l.depth, r.depth)};
  }

  // Whether the node over prims_[begin, end) splits; if so, partitions it at *mid and gives
  // both sides' bounds.
  bool ChooseSplit(uint32_t begin, uint32_t end, const Bounds2& bounds, int depth, bool parallel,
                   uint32_t* mid, Bounds2* left, Bounds2* right) const {
    const uint32_t n = end - begin;
    // The depth bound is what keeps traversal stacks from overflowing, so it wins over the
    // leaf size (which only gives way for more than max_leaf_size * 2^max_depth primitives).
    if (n == 1 || n <= config_.leaf_threshold || depth >= config_.max_depth) return false;

    // Keep enough levels in reserve for halving splits to reach max_leaf_size before
    // max_depth: SAH splits can peel off one primitive at a time (e.g. exponentially spaced
    // input), so without this an adversarial scene could exceed any fixed depth.
    const bool depth_guard = depth + LevelsNeeded(n, config_.max_leaf_size) >= config_.max_depth;
    if (!depth_guard) {
      BinMapping mapping;
      SahSplit sah;
      // No more bins than primitives: the sweep then costs no more than the binning.
      const int bin_count = int(std::min<uint32_t>(n, uint32_t(config_.bin_count)));
      if (MakeMapping(bounds.centroid, bin_count, &mapping) &&
          FindSahSplit(begin, end, mapping, parallel, &sah)) {
        const double area = bounds.box.HalfArea();
        const double leaf_cost = config_.intersection_cost * double(n) * area;
        const double split_cost =
            config_.traversal_cost * area + config_.intersection_cost * sah.cost;
        if (n <= config_.max_leaf_size && !(split_cost < leaf_cost)) return false;
        *mid = Partition(begin, end, sah.bin);
        LANES_CHECK(*mid - begin == sah.left.count);
        *left = {sah.left.box, sah.left.centroid};
        *right = {sah.right.box, sah.right.centroid};
        return true;
      }
      if (n <= config_.max_leaf_size) return false;
    }
    *mid = MedianSplit(begin, end, bounds.centroid, left, right);
    return true;
  }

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

  // What binning reads and writes, copied into locals: bin_of is a byte array, and a byte
  // store may alias anything, so through the members every primitive would reload every
  // pointer and the mapping after writing its bin.
  struct BinContext {
    const uint32_t* prims;
    const BBox* boxes;
    const Vec3* centroids;
    uint8_t* bin_of;
    BinMapping mapping;
  };

  // Adds primitive prims[i] to its bin and notes the bin for Partition(), prefetching (if
  // kPrefetch) the one kPrefetchAhead positions further on.
  template <int kAxis, bool kPrefetch>
  static void BinOne(const BinContext& ctx, uint32_t i, uint32_t end, Bin* bins) {
    if (kPrefetch && i + kPrefetchAhead < end) {
      const uint32_t q = ctx.prims[i + kPrefetchAhead];
      __builtin_prefetch(&ctx.boxes[q]);
      __builtin_prefetch(&ctx.centroids[q]);
    }
    const uint32_t p = ctx.prims[i];
    const F4 c = LoadVec3(ctx.centroids[p]);
    const int bin = ctx.mapping(c[kAxis]);
    ctx.bin_of[i] = uint8_t(bin);
    bins[bin].Add(ctx.boxes[p], c);
  }

  // Neighbouring primitives mostly fall into the same bin (meshes come in scan order and
  // partitioning keeps it), and each update of a bin waits for the previous one's store. Over
  // kBinCopies bin arrays, primitive by primitive in turn, those chains run side by side; the
  // copies are merged after (exactly: min, max and counts do not depend on order).
  template <int kAxis, bool kPrefetch>
  void BinRange(uint32_t begin, uint32_t end, const BinMapping& mapping, Bin* bins) const {
    const BinContext ctx{prims_, boxes_.data(), centroids_.data(), bin_of_, mapping};
    if (end - begin < kBinCopiesFrom) {
      for (uint32_t i = begin; i < end; ++i) BinOne<kAxis, kPrefetch>(ctx, i, end, bins);
      return;
    }
    const int bin_count = mapping.last + 1;
    Bin extra[kBinCopies - 1][BinnedSahConfig::kMaxBins];
    for (auto& copy : extra)
      for (int b = 0; b < bin_count; ++b) copy[b].Clear();
    uint32_t i = begin;
    for (; i + kBinCopies <= end; i += kBinCopies) {
      BinOne<kAxis, kPrefetch>(ctx, i, end, bins);
      for (int k = 1; k < kBinCopies; ++k) BinOne<kAxis, kPrefetch>(ctx, i + k, end, extra[k - 1]);
    }
    for (; i < end; ++i) BinOne<kAxis, kPrefetch>(ctx, i, end, bins);
    for (const auto& copy : extra)
      for (int b = 0; b < bin_count; ++b) bins[b].Merge(copy[b]);
  }
  void BinRange(uint32_t begin, uint32_t end, const BinMapping& mapping, bool prefetch, Bin* bins) const {
    WithAxis(mapping.axis, [&](auto axis) {
      if (prefetch) {
        BinRange<axis(), true>(begin, end, mapping, bins);
      } else {
        BinRange<axis(), false>(begin, end, mapping, bins);
      }
    });
  }

  // Bins [begin, end) and sweeps the bin boundaries for the cheapest split. Min/max and
  // integer counts are exact in any order, so parallel binning gives the same bins as serial.
  bool FindSahSplit(uint32_t begin, uint32_t end, const BinMapping& mapping, bool parallel,
                    SahSplit* best) const {
    const int bin_count = mapping.last + 1;
    const bool prefetch = end - begin > kPrefetchFrom;
    BinSet set(bin_count);
    if (parallel && end - begin > config_.parallel_binning_threshold) {
      set = tbb::parallel_reduce(
          tbb::blocked_range<uint32_t>(begin, end, kParallelGrain), set,
          [&](const tbb::blocked_range<uint32_t>& r, BinSet acc) {
            BinRange(r.begin(), r.end(), mapping, prefetch, acc.bins);
            return acc;
          },
          [](BinSet a, const BinSet& b) {
            for (int i = 0; i < a.size; ++i) a.bins[i].Merge(b.bins[i]);
            return a;
          });
    } else {
      BinRange(begin, end, mapping, prefetch, set.bins);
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
  std::atomic<uint32_t> next_slot_{0};
  tbb::concurrent_vector<TaskLink> links_;
  tbb::enumerable_thread_specific<TreeVector<Bvh2Node>> scratch_;
};

}  // namespace

Bvh2 BuildBinnedSah(std::span<const BBox> boxes, std::span<const Vec3> centroids,
                    const BinnedSahConfig& config) {
  LANES_CHECK(boxes.size() == centroids.size());
  LANES_CHECK(config.bin_count >= 2 && config.bin_count <= BinnedSahConfig::kMaxBins);
  LANES_CHECK(config.max_leaf_size >= 1 && config.max_leaf_size < kInteriorFlag);
  LANES_CHECK(config.max_depth >= 0 && config.max_depth <= kBvhMaxDepth);
  // 2n - 1 slots must be addressable by uint32_t, and leaf counts stay below the flag.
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

  // Uninitialised, and only its first tree.info.nodes slots are ever touched: a binary tree
  // over n primitives has at most 2 n - 1 nodes, but leaves of several primitives make far
  // fewer, and the untouched pages are never faulted in.
  TreeVector<Bvh2Node> pool(2 * size_t(n) - 1);
  TreeVector<uint8_t> bin_of(n);
  Builder builder(boxes, centroids, config, prims, bin_of.data(), pool.data());
  const PlacedSubtree tree = builder.Build(0, n, root, 0);
  LANES_CHECK(tree.info.depth <= config.max_depth && builder.SlotsUsed() == tree.info.nodes);
  bvh.max_depth = tree.info.depth;

  bvh.nodes.resize(tree.info.nodes);
  Compact(pool.data(), builder.links(), bvh.nodes.data(), tree.slot, 0, tree.info.nodes);
  return bvh;
}

}  // namespace lanes
