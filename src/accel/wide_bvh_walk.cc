#include "accel/wide_bvh_walk.h"

#include <vector>

#include "core/error.h"

namespace lanes {
namespace {

/// A child waiting on the walk's stack, with the distance at which the ray enters its box.
struct Pending {
  uint32_t ref;
  float entry;
};

template <int N>
class Walk {
 public:
  Walk(const WideBvh& bvh, const PreparedRay& r, WalkCounts* counts)
      : nodes_(bvh.Nodes<N>()),
        blocks_(bvh.blocks.data()),
        r_(r),
        octant_(OctantOrderOf(r.near_is_hi)),
        counts_(counts) {}

  /// Closest hit from `root`, visiting hit children in the node's octant order as the
  /// single-ray kernel does when a node fills one vector (SingleInOctantOrder).
  TriangleHit Closest(uint32_t root) {
    TriangleHit best;
    best.t = r_.tfar;
    uint32_t current = root;
    while (true) {
      if (!IsLeafRef(current)) {
        // Pushed in the node's order for the ray's octant, farthest first.
        const WideNode<N>& node = nodes_[current];
        Pending child[N];
        bool is_hit[N];
        HitChildren(current, best.t, child, is_hit);
        for (int i = 0; i < N; ++i) {
          const int slot = node.order[octant_.list][octant_.backwards ? N - 1 - i : i];
          if (is_hit[slot]) stack_.push_back(child[slot]);
        }
      } else {
        Leaf(current, [&](float t, float u, float v, uint32_t prim) {
          if (t < best.t || (t == best.t && prim < best.prim)) best = {t, u, v, prim};
          return false;
        });
      }
      // The next pending child the best hit has not passed since it was pushed.
      const float cull = WidenDistance(best.t);
      while (!stack_.empty() && stack_.back().entry > cull) stack_.pop_back();
      if (stack_.empty()) break;
      current = stack_.back().ref;
      stack_.pop_back();
    }
    if (!best.Hit()) best = TriangleHit{};
    return best;
  }

  /// Any hit from `root`, visiting hit children from the highest slot down as the any-hit
  /// kernel does when a node fills one vector.
  bool Any(uint32_t root) {
    stack_.push_back({root, 0.0f});
    while (!stack_.empty()) {
      const uint32_t current = stack_.back().ref;
      stack_.pop_back();
      if (!IsLeafRef(current)) {
        Pending child[N];
        bool is_hit[N];
        HitChildren(current, r_.tfar, child, is_hit);
        for (int i = 0; i < N; ++i) {
          if (is_hit[i]) stack_.push_back(child[i]);
        }
      } else if (Leaf(current, [](float, float, float, uint32_t) { return true; })) {
        return true;
      }
    }
    return false;
  }

 private:
  /// Tests the child boxes of node `index` against [tnear, tmax]: child[i] is slot i's
  /// reference and entry distance, is_hit[i] whether the ray enters its box.
  void HitChildren(uint32_t index, float tmax, Pending child[N], bool is_hit[N]) {
    const WideNode<N>& node = nodes_[index];
    ++counts_->nodes;
    for (int i = 0; i < N; ++i) {
      const float lo[3] = {node.bounds[0][i], node.bounds[1][i], node.bounds[2][i]};
      const float hi[3] = {node.bounds[3][i], node.bounds[4][i], node.bounds[5][i]};
      child[i].ref = node.child[i];
      is_hit[i] = IntersectBox(r_, lo, hi, tmax, &child[i].entry);
    }
  }

  /// Tests the triangles of leaf `ref`; calls hit(t, u, v, prim) for each hit in
  /// [tnear, tfar] and returns true as soon as it does.
  template <typename Hit>
  bool Leaf(uint32_t ref, Hit&& hit) {
    const uint32_t count = LeafTriangleCount(ref);
    ++counts_->leaves;
    counts_->triangles += count;
    const float* rows[9];
    for (int row = 0; row < 9; ++row) rows[row] = LeafRow(blocks_, ref, row);
    for (uint32_t k = 0; k < count; ++k) {
      const float p0[3] = {rows[0][k], rows[1][k], rows[2][k]};
      const float p1[3] = {rows[3][k], rows[4][k], rows[5][k]};
      const float p2[3] = {rows[6][k], rows[7][k], rows[8][k]};
      float t, u, v;
      if (!IntersectTriangle(r_, p0, p1, p2, &t, &u, &v) || !(t >= r_.tnear && t <= r_.tfar)) continue;
      if (hit(t, u, v, LeafPrim(blocks_, ref, k))) return true;
    }
    return false;
  }

  const WideNode<N>* nodes_;
  const TriBlock* blocks_;
  const PreparedRay& r_;
  const OctantOrder octant_;  // which of a node's lists the closest-hit walk follows
  WalkCounts* counts_;
  std::vector<Pending> stack_;
};

/// Runs `walk` on a Walk of the tree's width, or returns `empty` for a tree with nothing in it.
template <typename Result, typename Run>
Result WithWalk(const WideBvh& bvh, const Ray& ray, WalkCounts* counts, Result empty, Run&& run) {
  PreparedRay r;
  if (bvh.root == kEmptyChild || !PrepareRay(ray, &r)) return empty;
  ++counts->rays;
  switch (bvh.width) {
    case 4: {
      Walk<4> walk(bvh, r, counts);
      return run(walk);
    }
    case 8: {
      Walk<8> walk(bvh, r, counts);
      return run(walk);
    }
    default: {
      LANES_CHECK(bvh.width == 16);
      Walk<16> walk(bvh, r, counts);
      return run(walk);
    }
  }
}

}  // namespace

TriangleHit WalkClosest(const WideBvh& bvh, const Ray& ray, WalkCounts* counts) {
  return WithWalk(bvh, ray, counts, TriangleHit{}, [&](auto& walk) { return walk.Closest(bvh.root); });
}

bool WalkAny(const WideBvh& bvh, const Ray& ray, WalkCounts* counts) {
  return WithWalk(bvh, ray, counts, false, [&](auto& walk) { return walk.Any(bvh.root); });
}

}  // namespace lanes
