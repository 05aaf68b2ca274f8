// Per-target packet walk of a wide BVH: K rays in the lanes, one child box at a time, with
// the hybrid switch to single-ray walks below nodes few rays still need.

#if defined(LANES_SIMD_PACKET_WALK_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef LANES_SIMD_PACKET_WALK_INL_H_
#undef LANES_SIMD_PACKET_WALK_INL_H_
#else
#define LANES_SIMD_PACKET_WALK_INL_H_
#endif

#include <hwy/highway.h>

#include <algorithm>
#include <cmath>

#include "simd/hit_epilog-inl.h"
#include "simd/packet-inl.h"
#include "simd/packet_frustum-inl.h"
#include "simd/packet_leaf-inl.h"
#include "simd/single_walk-inl.h"
#include "simd/traverse_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace traverse {

/// Packet traversal (after Embree's BVHNIntersectorKHybrid): a stack entry is a node and
/// every ray's entry distance into it (NaN for rays that miss it), so a ray drops out of a
/// subtree as soon as its own closest hit is nearer than its entry. At an interior node the
/// packet's frustum first culls children no ray can enter (FrustumChildren: most of them
/// on primary rays), each remaining child box is tested against all K rays, and the hit
/// children are pushed farthest first by their nearest ray's entry. A leaf is tested one
/// triangle against all rays at a time, or one ray against all triangles at a time when few
/// rays reach it (SparseLeaf). kHybrid: a node that at most `switch_threshold` rays still
/// need is finished by single-ray traversal of each of them, which wastes no lanes on
/// incoherent rays deeper in the tree. kOneOctant: all rays' directions have the same signs,
/// so each axis's entry and exit planes are chosen once for the packet (as for single
/// rays), not per lane, and the frustum exists. `stats` hears of every node and leaf the
/// packet visits, and of the hybrid switch's single-ray walks.
template <int N, int K, bool kAny, bool kHybrid, bool kOneOctant, class Stats = NoWalkStats>
HWY_NOINLINE void PacketTraverse(const WideNode<N>* nodes, const TriBlock* blocks, uint32_t root,
                                 int switch_threshold, Packet<K>* p, Stats stats = {}) {
  const hn::CappedTag<float, K> d;
  using V = hn::Vec<decltype(d)>;
  const size_t lanes = hn::Lanes(d);
  const uint32_t chunk_bits = lanes >= 32 ? ~0u : (1u << lanes) - 1;
  constexpr int kCapacity = StackCapacity(N, kWideMaxDepth);
  alignas(64) float stack_dist[kCapacity][K];
  uint32_t stack_ref[kCapacity];
  alignas(64) float child_dist[N][K];
  float child_min[N];
  int order[N];

  const uint32_t octant = kOneOctant ? p->octant : 0;
  const int near_x = octant & 1 ? 3 : 0, near_y = octant & 2 ? 4 : 1, near_z = octant & 4 ? 5 : 2;
  const int far_x = 3 - near_x, far_y = 5 - near_y, far_z = 7 - near_z;
  for (int l = 0; l < K; ++l) stack_dist[0][l] = std::isnan(p->t[l]) ? kNaN : p->tnear[l];
  stack_ref[0] = root;
  int size = 1;
  const V nan = hn::Set(d, kNaN), inf = hn::Set(d, kInf), zero = hn::Zero(d);
  while (size > 0) {
    --size;
    const uint32_t ref = stack_ref[size];
    const float* dist = stack_dist[size];
    uint32_t active_bits = 0;
    for (size_t c = 0; c < size_t(K); c += lanes) {
      const auto active = hn::Le(hn::Load(d, dist + c), Widen(d, hn::Load(d, p->t + c)));
      active_bits |= MaskBits(d, active) << c;
    }
    if (active_bits == 0) continue;

    if constexpr (kHybrid) {
      if (__builtin_popcount(active_bits) <= switch_threshold) {
        for (uint32_t bits = active_bits; bits != 0; bits &= bits - 1) {
          const int l = __builtin_ctz(bits);
          SingleHit hit = LaneHit(*p, l);
          const bool done =
              SingleTraverse<N, kAny>(nodes, blocks, ref, RayOfLane(*p, l), &hit, stats);
          HitEpilog<kAny>::Lane(done, hit, l, p);
        }
        if (kAny && p->occluded == p->valid) return;
        continue;
      }
    }

    if (IsLeafRef(ref)) {
      stats.Leaf(ref);
      if (HWY_UNLIKELY(HasShapes(ref))) {
        const ShapeLeafHeader header = LeafHeader(blocks, ref);
        if (header.triangles != 0) {
          PacketTriangles<K, kAny, kOneOctant>(blocks, header.triangles, active_bits, dist, p);
        }
        PacketShapes<K, kAny>(blocks, ref, header, dist, p);
      } else if (!PacketTriangles<K, kAny, kOneOctant>(blocks, ref, active_bits, dist, p)) {
        continue;
      }
      if constexpr (kAny) {
        if (p->occluded == p->valid) return;
      } else if (kOneOctant && p->frustum) {
        p->ShrinkFrustum();
      }
      continue;
    }

    stats.Node();
    const WideNode<N>& node = nodes[ref];
    const int children = ChildCount(node);
    // Children some ray may enter: all of them, or those the packet's frustum overlaps.
    uint32_t candidates = children >= 32 ? ~0u : (1u << children) - 1;
    if constexpr (kOneOctant) {
      if (p->frustum) candidates &= FrustumChildren(node, near_x, near_y, near_z, *p);
    }
    uint32_t hit_children = 0;
    for (int j = 0; j < children; ++j) child_min[j] = kInf;
    for (size_t c = 0; c < size_t(K); c += lanes) {
      if (((active_bits >> c) & chunk_bits) == 0) {
        for (int j = 0; j < children; ++j) hn::Store(nan, d, child_dist[j] + c);
        continue;
      }
      const V ox = hn::Load(d, p->ox + c), oy = hn::Load(d, p->oy + c), oz = hn::Load(d, p->oz + c);
      const V ix = hn::Load(d, p->ix + c), iy = hn::Load(d, p->iy + c), iz = hn::Load(d, p->iz + c);
      const V tnear = hn::Load(d, p->tnear + c), best = hn::Load(d, p->t + c);
      const auto active = hn::Le(hn::Load(d, dist + c), Widen(d, best));
      // Rays of a packet may point different ways: pick entry and exit planes per lane.
      const auto neg_x = hn::Lt(ix, zero), neg_y = hn::Lt(iy, zero), neg_z = hn::Lt(iz, zero);
      for (uint32_t bits = candidates; bits != 0; bits &= bits - 1) {
        const int j = __builtin_ctz(bits);
        V t0, t1;
        // As in SlabRay::Interval: a NaN slab leaves the accumulated interval alone.
        if constexpr (kOneOctant) {
          const V nx = (hn::Set(d, node.bounds[near_x][j]) - ox) * ix;
          const V fx = (hn::Set(d, node.bounds[far_x][j]) - ox) * ix;
          const V ny = (hn::Set(d, node.bounds[near_y][j]) - oy) * iy;
          const V fy = (hn::Set(d, node.bounds[far_y][j]) - oy) * iy;
          const V nz = (hn::Set(d, node.bounds[near_z][j]) - oz) * iz;
          const V fz = (hn::Set(d, node.bounds[far_z][j]) - oz) * iz;
          t0 = hn::Max(nz, hn::Max(ny, hn::Max(nx, tnear)));
          t1 = hn::Min(fz, hn::Min(fy, hn::Min(fx, best)));
        } else {
          const V lx = (hn::Set(d, node.bounds[0][j]) - ox) * ix;
          const V hx = (hn::Set(d, node.bounds[3][j]) - ox) * ix;
          const V ly = (hn::Set(d, node.bounds[1][j]) - oy) * iy;
          const V hy = (hn::Set(d, node.bounds[4][j]) - oy) * iy;
          const V lz = (hn::Set(d, node.bounds[2][j]) - oz) * iz;
          const V hz = (hn::Set(d, node.bounds[5][j]) - oz) * iz;
          t0 = hn::Max(hn::IfThenElse(neg_z, hz, lz),
                       hn::Max(hn::IfThenElse(neg_y, hy, ly),
                               hn::Max(hn::IfThenElse(neg_x, hx, lx), tnear)));
          t1 = hn::Min(
              hn::IfThenElse(neg_z, lz, hz),
              hn::Min(hn::IfThenElse(neg_y, ly, hy), hn::Min(hn::IfThenElse(neg_x, lx, hx), best)));
        }
        const auto m = hn::And(active, hn::Le(t0, Widen(d, t1)));
        hn::Store(hn::IfThenElse(m, t0, nan), d, child_dist[j] + c);
        if (!hn::AllFalse(d, m)) {
          hit_children |= 1u << j;
          if constexpr (!kAny) {
            child_min[j] =
                std::min(child_min[j], hn::GetLane(hn::MinOfLanes(d, hn::IfThenElse(m, t0, inf))));
          }
        }
      }
    }
    int n = 0;
    for (uint32_t bits = hit_children; bits != 0; bits &= bits - 1)
      order[n++] = __builtin_ctz(bits);
    if constexpr (!kAny) {
      // Farthest first, so that the nearest child is popped next.
      for (int a = 1; a < n; ++a) {
        const int key = order[a];
        int b = a;
        for (; b > 0 && child_min[order[b - 1]] < child_min[key]; --b) order[b] = order[b - 1];
        order[b] = key;
      }
    }
    for (int a = 0; a < n; ++a) {
      const int j = order[a];
      for (size_t c = 0; c < size_t(K); c += lanes) {
        hn::Store(hn::Load(d, child_dist[j] + c), d, stack_dist[size] + c);
      }
      stack_ref[size] = node.child[j];
      if (a + 1 < n) PrefetchChild(nodes, blocks, node.child[j]);  // the last one is next
      ++size;
    }
  }
}

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_PACKET_WALK_INL_H_
