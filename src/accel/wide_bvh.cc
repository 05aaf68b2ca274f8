#include "accel/wide_bvh.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_invoke.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "accel/bvh_stats.h"
#include "accel/leaf_packing.h"
#include "core/error.h"
#include "simd/wide_bvh_layout.h"

namespace lanes {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

static_assert(kWideMaxDepth >= kBvhMaxDepth,
              "a collapsed tree is never deeper than its binary tree");

// Fills node.order from the child boxes (the first n slots used): for each octant list p,
// the unused slots, then the used ones by the box centre's projection on p's diagonal,
// largest (farthest) first. Ties keep slot order, so the tree is the same for any thread
// count.
template <int N>
void FillOctantOrders(WideNode<N>* node, int n) {
  const int unused = N - n;
  for (int p = 0; p < 4; ++p) {
    const float sign[3] = {(p & 1) ? -1.0f : 1.0f, (p & 2) ? -1.0f : 1.0f, 1.0f};
    uint8_t* list = node->order[p];
    for (int k = 0; k < unused; ++k) list[k] = uint8_t(n + k);
    float key[N];
    // A stable insertion sort of the used slots: 16 at most, where std::stable_sort would
    // allocate a buffer per list.
    for (int k = 0; k < n; ++k) {
      key[k] = 0.0f;
      for (int a = 0; a < 3; ++a) key[k] += sign[a] * (node->bounds[a][k] + node->bounds[3 + a][k]);
      if (!std::isfinite(key[k])) key[k] = 0.0f;  // overflow: any place will do
      int j = unused + k;
      for (; j > unused && key[k] > key[list[j - 1]]; --j) list[j] = list[j - 1];
      list[j] = uint8_t(k);
    }
  }
}

template <int N>
class Collapser {
 public:
  Collapser(const Bvh2& bvh, const CollapseOptions& options, const RangeBoundsFn& range_bounds)
      : bvh_(bvh),
        range_bounds_(range_bounds),
        merge_(options.merge_leaf_triangles),
        parallel_cut_(options.parallel_cut_triangles),
        first_shape_(options.first_shape) {}

  void Run(CollapsedTree* out) {
    if (!bvh_.nodes.empty()) {
      // A wide node takes at least one binary interior node and a wide leaf at least one
      // binary leaf (bar the rare oversized leaves SplitLeaf cuts up), so neither array
      // reallocates: growing by doubling copied them and faulted in fresh pages each time.
      // Only the part that is written becomes resident.
      node_lines_.reserve((bvh_.nodes.size() / 2 + 1) * kLinesPerNode);
      leaves_.reserve(bvh_.nodes.size() / 2 + 1);
      ComputeSubtrees();
      cut_split_.assign(bvh_.nodes.size() * N, 0);
      node_split_.assign(bvh_.nodes.size(), 1);
      Cut(0);
      if (LeafLike(0)) {
        const Bvh2Node& r = bvh_.nodes[0];
        root_ = EmitLeaf(first_[0], count_[0], r.lo, r.hi);
      } else {
        root_ = NewNode();
        FillNode(0, root_);
      }
    }
    WideBvh& wide = out->bvh;
    wide.width = N;
    wide.node_count = node_count_;
    wide.node_storage = std::move(node_lines_);  // written in place: no copy
    FillOrders(&wide);
    wide.root = root_;
    out->leaves = std::move(leaves_);
    out->block_count = block_count_;
  }

 private:
  // Triangle range of every binary subtree, and whether it is one contiguous range (the
  // in-place builder makes it so; checked rather than assumed, since merging relies on it).
  void ComputeSubtrees() {
    const size_t n = bvh_.nodes.size();
    first_.resize(n);
    count_.resize(n);
    contiguous_.resize(n);
    // Children come after their parent in the array, so one backward pass sees them first.
    for (size_t i = n; i-- > 0;) {
      const Bvh2Node& node = bvh_.nodes[i];
      if (node.IsLeaf()) {
        first_[i] = node.offset;
        count_[i] = node.count;
        contiguous_[i] = 1;
      } else {
        const uint32_t l = uint32_t(i + 1), r = node.offset;
        first_[i] = first_[l];
        count_[i] = count_[l] + count_[r];
        contiguous_[i] = contiguous_[l] && contiguous_[r] && first_[r] == first_[l] + count_[l];
      }
    }
  }

  // The cut: which binary interior nodes become wide nodes, and which are opened into the
  // wide node above them. It minimises the wide nodes' summed surface area, the SAH cost of
  // their visits (the leaves are fixed by the merge rule), by dynamic programming up the
  // binary tree: the collapse of Ylitie, Karras, Laine 2017, "Efficient Incoherent Ray
  // Traversal on GPUs Through Compressed Wide BVHs", without their choice of leaves. It
  // needs far fewer wide nodes than opening the largest child first, and every ray kind
  // traces faster through them.
  //
  // Cut(b) returns at_most[k - 1], the least area of wide nodes in which subtree b reaches
  // its parent as at most k children, and records how in cut_split_[b * N + k - 1]: 0 for
  // as one child (a leaf, or a wide node of its own), else how many of the k its left
  // subtree takes. node_split_[b] is how b shares the N slots between its subtrees when it
  // is a wide node.
  struct CutCost {
    std::array<double, N> at_most;
    // Leaves under the subtree, capped at N: a budget past them buys nothing more (all
    // opened, no wide node left), which keeps the search short for the many small subtrees.
    int items;
  };
  CutCost Cut(uint32_t b) {
    CutCost out;
    if (LeafLike(b)) {
      out.at_most.fill(0.0);
      out.items = 1;
      return out;
    }
    CutCost left, right;
    // Large subtrees' cuts in parallel: each writes only its own nodes' entries.
    if (count_[b] > parallel_cut_) {
      tbb::parallel_invoke([&] { left = Cut(b + 1); }, [&] { right = Cut(bvh_.nodes[b].offset); });
    } else {
      left = Cut(b + 1);
      right = Cut(bvh_.nodes[b].offset);
    }
    out.items = std::min(N, left.items + right.items);
    // Opened: the subtrees' own cuts side by side, i children from the left and k - i from
    // the right, i only where neither side gets more than its items.
    double open[N + 1];
    uint8_t open_split[N + 1];
    for (int k = 2; k <= out.items; ++k) {
      const int lo = std::max(1, k - right.items), hi = std::min(k - 1, left.items);
      open[k] = std::numeric_limits<double>::infinity();
      open_split[k] = uint8_t(lo);
      for (int i = lo; i <= hi; ++i) {
        const double c = left.at_most[i - 1] + right.at_most[k - i - 1];
        if (c < open[k]) {
          open[k] = c;
          open_split[k] = uint8_t(i);
        }
      }
    }
    for (int k = out.items + 1; k <= N; ++k) {
      open[k] = open[out.items];
      open_split[k] = open_split[out.items];
    }
    // A wide node of its own: its area, and its subtrees cut into at most N children.
    out.at_most[0] = bvh_.nodes[b].HalfArea() + open[N];
    node_split_[b] = open_split[N];
    uint8_t* split = &cut_split_[size_t(b) * N];
    for (int k = 2; k <= N; ++k) {
      const bool opened = open[k] < out.at_most[0];
      out.at_most[k - 1] = opened ? open[k] : out.at_most[0];
      split[k - 1] = opened ? open_split[k] : 0;
    }
    return out;
  }

  // Appends the children in which subtree b reaches its parent under a budget of k.
  void CutChildren(uint32_t b, int k, uint32_t* children, int* n) const {
    const int left = cut_split_[size_t(b) * N + k - 1];
    if (left == 0) {
      children[(*n)++] = b;
      return;
    }
    CutChildren(b + 1, left, children, n);
    CutChildren(bvh_.nodes[b].offset, k - left, children, n);
  }

  bool LeafLike(uint32_t b) const {
    return bvh_.nodes[b].IsLeaf() || (count_[b] <= merge_ && contiguous_[b]);
  }

  // Fills wide node `index` from the binary interior node `b`.
  void FillNode(uint32_t b, uint32_t index) {
    uint32_t children[N];
    int n = 0;
    const int left = node_split_[b];
    CutChildren(b + 1, left, children, &n);
    CutChildren(bvh_.nodes[b].offset, N - left, children, &n);

    // Written in place (a 512-byte node copied from the stack is a large part of this
    // function's time); the reference is fetched again after anything that may add nodes.
    {
      WideNode<N>& node = NodeAt(index);
      for (int k = 0; k < N; ++k) {
        const Bvh2Node* c = k < n ? &bvh_.nodes[children[k]] : nullptr;
        for (int a = 0; a < 3; ++a) {
          node.bounds[a][k] = c ? c->lo[a] : kInf;
          node.bounds[3 + a][k] = c ? c->hi[a] : -kInf;
        }
        node.child[k] = kEmptyChild;
      }
    }
    // Leaves first, then the interior children as one contiguous run of nodes, so a node's
    // children sit side by side in memory before their own subtrees.
    uint32_t pending[N];
    int pending_count = 0;
    for (int k = 0; k < n; ++k) {
      const uint32_t c = children[k];
      if (LeafLike(c)) {
        const uint32_t ref = EmitLeaf(first_[c], count_[c], bvh_.nodes[c].lo, bvh_.nodes[c].hi);
        NodeAt(index).child[k] = ref;
      } else {
        const uint32_t child = NewNode();
        NodeAt(index).child[k] = child;
        pending[pending_count++] = uint32_t(k);
      }
    }
    for (int p = 0; p < pending_count; ++p) {
      const int k = int(pending[p]);
      FillNode(children[k], NodeAt(index).child[k]);
    }
  }

  // A new node at the end of the node array (contents unset).
  uint32_t NewNode() {
    node_lines_.resize(size_t(node_count_ + 1) * kLinesPerNode);
    return node_count_++;
  }
  WideNode<N>& NodeAt(uint32_t i) { return reinterpret_cast<WideNode<N>*>(node_lines_.data())[i]; }

  // A leaf over triangles [first, first + count) with box (lo, hi): one reference if it
  // fits, else a node splitting it into references that do.
  uint32_t EmitLeaf(uint32_t first, uint32_t count, const float lo[3], const float hi[3]) {
    if (count > kMaxLeafTriangles) return SplitLeaf(first, count, lo, hi);
    // Only the place is decided here; PackLeafBlocks writes all leaves at once, in parallel.
    const uint32_t block = block_count_;
    uint32_t shapes = 0;
    if (first_shape_ != 0xFFFFFFFFu) {
      for (uint32_t j = first; j < first + count; ++j) shapes += bvh_.prim_indices[j] >= first_shape_;
    }
    const uint32_t units = LeafUnits(count, shapes);
    if (uint64_t(block) + units - 1 > kMaxLeafBlock) {
      throw Error("scene too large for the wide BVH's leaf references (" +
                  std::to_string(count_[0]) + " triangles)");
    }
    block_count_ += units;
    leaves_.push_back({first, count, block, shapes});
    return shapes != 0 ? MakeShapeLeafRef(block, count) : MakeLeafRef(block, count);
  }

  // Binary leaves never exceed the builder's max_leaf_size (8), so this only runs for
  // builder settings with bigger leaves: the range is cut into up to N equal parts.
  uint32_t SplitLeaf(uint32_t first, uint32_t count, const float lo[3], const float hi[3]) {
    const uint32_t index = NewNode();
    const uint32_t parts =
        std::min<uint32_t>(N, (count + kMaxLeafTriangles - 1) / kMaxLeafTriangles);
    const uint32_t part = (count + parts - 1) / parts;
    WideNode<N> node;
    for (int k = 0; k < N; ++k) {
      for (int a = 0; a < 3; ++a) {
        node.bounds[a][k] = kInf;
        node.bounds[3 + a][k] = -kInf;
      }
      node.child[k] = kEmptyChild;
    }
    uint32_t k = 0;
    for (uint32_t begin = first; begin < first + count; begin += part, ++k) {
      const uint32_t n = std::min(part, first + count - begin);
      float plo[3], phi[3];
      range_bounds_(begin, n, plo, phi);
      for (int a = 0; a < 3; ++a) {
        node.bounds[a][k] = plo[a];
        node.bounds[3 + a][k] = phi[a];
      }
      node.child[k] = EmitLeaf(begin, n, plo, phi);
    }
    NodeAt(index) = node;
    return index;
  }

  // Every node's octant lists, from its finished boxes, in parallel: filled in FillNode they
  // were a large part of the serial collapse.
  static void FillOrders(WideBvh* out) {
    auto* nodes = reinterpret_cast<WideNode<N>*>(out->node_storage.data());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, out->node_count, 256),
                      [&](const tbb::blocked_range<size_t>& range) {
                        for (size_t i = range.begin(); i < range.end(); ++i) {
                          FillOctantOrders(&nodes[i], ChildCount(nodes[i]));
                        }
                      });
  }

  const Bvh2& bvh_;
  const RangeBoundsFn& range_bounds_;
  const uint32_t merge_;
  const uint32_t parallel_cut_;
  const uint32_t first_shape_;
  std::vector<uint32_t> first_, count_;
  std::vector<uint8_t> contiguous_;
  std::vector<uint8_t> cut_split_, node_split_;  // see Cut()
  static constexpr size_t kLinesPerNode = sizeof(WideNode<N>) / sizeof(NodeLine);
  static_assert(sizeof(WideNode<N>) % sizeof(NodeLine) == 0, "nodes are whole lines");
  TreeVector<NodeLine> node_lines_;  // the output's node storage, WideNode<N>[node_count_]
  uint32_t node_count_ = 0;
  TreeVector<LeafRange> leaves_;
  uint32_t block_count_ = 1;  // unit 0: the never-hit block
  uint32_t root_ = kEmptyChild;
};

// The whole collapse over one source of leaf triangles: nodes and leaf ranges, the leaves'
// blocks packed from the source, then the figures.
WideBvh Collapse(const Bvh2& bvh, const LeafSource& source, const CollapseOptions& options) {
  CollapsedTree tree = CollapseNodes(
      bvh, options, [&](uint32_t first, uint32_t count, float lo[3], float hi[3]) {
        LeafRangeBounds(source, first, count, lo, hi);
      });
  WideBvh wide = std::move(tree.bvh);
  MeasureWideBvh(bvh, &wide);
  if (wide.max_depth > kWideMaxDepth) {
    throw Error("wide BVH deeper than " + std::to_string(kWideMaxDepth) + " levels");
  }
  wide.blocks = PackLeafBlocks(tree.leaves, tree.block_count, source);
  return wide;
}

}  // namespace

CollapsedTree CollapseNodes(const Bvh2& bvh, const CollapseOptions& options,
                            const RangeBoundsFn& range_bounds) {
  LANES_CHECK(options.merge_leaf_triangles >= 1 &&
              options.merge_leaf_triangles <= kMaxLeafTriangles);
  CollapsedTree out;
  switch (options.width) {
    case 4:
      Collapser<4>(bvh, options, range_bounds).Run(&out);
      break;
    case 8:
      Collapser<8>(bvh, options, range_bounds).Run(&out);
      break;
    case 16:
      Collapser<16>(bvh, options, range_bounds).Run(&out);
      break;
    default:
      LANES_CHECK(false && "wide BVH width must be 4, 8 or 16");
  }
  return out;
}

WideBvh CollapseBvh(const Bvh2& bvh, const LeafTriangles& tris, const CollapseOptions& options) {
  return Collapse(bvh, LeafSource(tris), options);
}

WideBvh CollapseBvh(const Bvh2& bvh, std::span<const MeshSoA* const> meshes,
                    std::span<const uint32_t> offsets, const CollapseOptions& options,
                    std::span<const AnalyticShape> shapes) {
  LANES_CHECK(offsets.size() == meshes.size() + 1);
  LANES_CHECK(bvh.prim_indices.size() == offsets.back() + shapes.size());
  CollapseOptions with_shapes = options;
  if (!shapes.empty()) with_shapes.first_shape = offsets.back();
  return Collapse(bvh, LeafSource(meshes, offsets, bvh.prim_indices, shapes), with_shapes);
}

}  // namespace lanes
