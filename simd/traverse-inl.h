// Per-target wide-BVH traversal: single-ray, packet and hybrid kernels for N-wide nodes
// (N = 4, 8, 16) and K-ray packets (K = 4, 8, 16), whatever the target's lane count L.
// Included once per Highway target by the thin traverse_*.cc files through foreach_target.h;
// each of them starts with `#pragma GCC optimize("fp-contract=off")` (see below).
//
// Exactness. Every kernel must return the scalar reference's hits bit for bit (ties aside),
// so the triangle test repeats the reference's float operations in the same order, with no
// fused multiply-add: GCC would otherwise contract Highway's Mul + Sub into FMAs on the AVX2
// and AVX-512 targets (-ffp-contract=fast is its default even with -std=c++20), and FMA
// both changes t in the last bit and breaks the antisymmetry of the edge functions that
// watertightness rests on. Box tests only have to be conservative: they widen the exit
// distance by 2 gamma(3) (Ize 2013); the packet kernels keep the reference's
// (plane - origin) * (1 / d) form, the single-ray ones a multiply-add form (SlabRay).

#if defined(LANES_SIMD_TRAVERSE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef LANES_SIMD_TRAVERSE_INL_H_
#undef LANES_SIMD_TRAVERSE_INL_H_
#else
#define LANES_SIMD_TRAVERSE_INL_H_
#endif

#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "simd/ray_prep.h"
#include "simd/traverse.h"
#include "simd/traverse_internal.h"
#include "simd/wide_bvh_layout.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace traverse {

namespace hn = hwy::HWY_NAMESPACE;
using simd_detail::kWideMaxDepth;
using simd_detail::PreparedRay;
using simd_detail::StackCapacity;

inline constexpr float kInf = std::numeric_limits<float>::infinity();
inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// 2 gamma(3), as WidenDistance() in bvh_traversal.h.
inline constexpr float kWidenRelative = 2.0f * (3.0f * 0x1.0p-24f) / (1.0f - 3.0f * 0x1.0p-24f);
// Float lanes of the widest vector of this target: the size of lane scratch arrays.
inline constexpr size_t kMaxFloatLanes = HWY_MAX_BYTES / sizeof(float);

HWY_INLINE float WidenScalar(float t) { return t + std::fabs(t) * kWidenRelative; }

template <class D, class V = hn::Vec<D>>
HWY_INLINE V Widen(D d, V t) {
  // One rounding less than the scalar form, which only makes it tighter by an ulp of a
  // bound that is 6 ulps wide: still conservative.
  return hn::MulAdd(hn::Abs(t), hn::Set(d, kWidenRelative), t);
}

/// The mask as bits, lane 0 lowest (at most 16 lanes here).
template <class D>
HWY_INLINE uint32_t MaskBits(D d, hn::Mask<D> m) {
  uint8_t bytes[8] = {0};
  hn::StoreMaskBits(d, m, bytes);
  uint32_t bits;
  std::memcpy(&bits, bytes, sizeof(bits));
  return bits;
}

/// Starts fetching a child that waits on the stack, so that its cache misses overlap with the
/// work on its nearer siblings (the memory-bound case: trees far larger than the caches).
template <int N>
HWY_INLINE void PrefetchChild(const WideNode<N>* nodes, const TriBlock* blocks, uint32_t ref) {
  const char* p;
  size_t bytes;
  if (IsLeafRef(ref)) {
    p = reinterpret_cast<const char*>(blocks + LeafFirstBlock(ref));
    bytes = LeafBlocks(ref) * sizeof(TriBlock);
  } else {
    p = reinterpret_cast<const char*>(nodes + ref);
    bytes = sizeof(WideNode<N>);
  }
  for (size_t offset = 0; offset < bytes; offset += 64) hwy::Prefetch(p + offset);
}

/// Starts fetching the first line of every leaf among `node`'s children in `hit` (slot
/// order) as soon as the node is tested: on large meshes a leaf's rows are rarely cached, and
/// the first load of them was the single-ray walk's longest stall (perf annotate). Diffuse
/// rays: +2.8% on the 1M blob, +4% on the dragon. Prefetching hit nodes' first line as well
/// made them 8% slower, a branch-free prefetch of the first two leaves 4% slower, and two
/// lines a leaf gained nothing.
/// `children` is the node's child row as loaded.
template <int N, class DU>
HWY_INLINE void PrefetchLeafChildren(DU du, const WideNode<N>& node, hn::Vec<DU> children,
                                     hn::Mask<DU> hit, const TriBlock* blocks) {
  const auto leaves =
      hn::And(hit, hn::Ne(hn::And(children, hn::Set(du, kLeafBit)), hn::Zero(du)));
  for (uint32_t bits = MaskBits(du, leaves); bits != 0; bits &= bits - 1) {
    hwy::Prefetch(blocks + LeafFirstBlock(node.child[__builtin_ctz(bits)]));
  }
}

// ---- Watertight ray/triangle test -----------------------------------------------------------

/// The reference's double-precision retry, for the lanes in `redo` (those with an edge
/// function exactly 0): rare, so it goes through memory lane by lane.
template <class D, class V = hn::Vec<D>>
HWY_NOINLINE void RedoEdgeFunctionsInDouble(D d, hn::Mask<D> redo, V sax, V say, V sbx, V sby,
                                            V scx, V scy, V* eu, V* ev, V* ew) {
  alignas(64) float a[6][kMaxFloatLanes];
  alignas(64) float e[3][kMaxFloatLanes];
  hn::Store(sax, d, a[0]);
  hn::Store(say, d, a[1]);
  hn::Store(sbx, d, a[2]);
  hn::Store(sby, d, a[3]);
  hn::Store(scx, d, a[4]);
  hn::Store(scy, d, a[5]);
  hn::Store(*eu, d, e[0]);
  hn::Store(*ev, d, e[1]);
  hn::Store(*ew, d, e[2]);
  for (uint32_t bits = MaskBits(d, redo); bits != 0; bits &= bits - 1) {
    const int i = __builtin_ctz(bits);
    simd_detail::EdgeFunctionsInDouble(a[0][i], a[1][i], a[2][i], a[3][i], a[4][i], a[5][i],
                                       &e[0][i], &e[1][i], &e[2][i]);
  }
  *eu = hn::Load(d, e[0]);
  *ev = hn::Load(d, e[1]);
  *ew = hn::Load(d, e[2]);
}

/// Woop, Benthin, Wald 2013, "Watertight Ray/Triangle Intersection" (JCGT 2(1)), two-sided,
/// one triangle/ray pair per lane, with the float operations of IntersectTriangle() in
/// bvh_traversal.h in the same order. p{0,1,2}{x,y,z} are the corners' kx, ky, kz components,
/// o{x,y,z} the origin's, s{x,y,z} the shear. Returns the lanes of `lanes` (those that hold
/// a triangle) that hit in [tnear, tmax] at a finite t; t, u, v are filled only when one of
/// them passes the edge test.
template <class D, class V = hn::Vec<D>>
HWY_INLINE hn::Mask<D> Watertight(D d, hn::Mask<D> lanes, V p0x, V p0y, V p0z, V p1x, V p1y,
                                  V p1z, V p2x, V p2y, V p2z, V ox, V oy, V oz, V sx, V sy, V sz,
                                  V tnear, V tmax, V* t, V* u, V* v) {
  const V ax = p0x - ox, ay = p0y - oy, az = p0z - oz;
  const V bx = p1x - ox, by = p1y - oy, bz = p1z - oz;
  const V cx = p2x - ox, cy = p2y - oy, cz = p2z - oz;
  const V sax = ax - sx * az, say = ay - sy * az;
  const V sbx = bx - sx * bz, sby = by - sy * bz;
  const V scx = cx - sx * cz, scy = cy - sy * cz;
  V eu = scx * sby - scy * sbx;
  V ev = sax * scy - say * scx;
  V ew = sbx * say - sby * sax;
  const V zero = hn::Zero(d);
  const auto redo =
      hn::And(lanes, hn::Or(hn::Or(hn::Eq(eu, zero), hn::Eq(ev, zero)), hn::Eq(ew, zero)));
  if (HWY_UNLIKELY(!hn::AllFalse(d, redo))) {
    RedoEdgeFunctionsInDouble(d, redo, sax, say, sbx, sby, scx, scy, &eu, &ev, &ew);
  }
  const auto any_negative = hn::Or(hn::Or(hn::Lt(eu, zero), hn::Lt(ev, zero)), hn::Lt(ew, zero));
  const auto any_positive = hn::Or(hn::Or(hn::Gt(eu, zero), hn::Gt(ev, zero)), hn::Gt(ew, zero));
  const V det = eu + ev + ew;
  // As the reference: a zero det (degenerate) or a non-finite one (overflowed edge
  // functions) never hits, and neither does a non-finite t.
  const V inf = hn::Set(d, kInf);
  const V abs_det = hn::Abs(det);
  const auto inside =
      hn::AndNot(hn::And(any_negative, any_positive),
                 hn::And(lanes, hn::And(hn::Gt(abs_det, zero), hn::Lt(abs_det, inf))));
  // Most triangles a ray meets are misses: skip the division for them.
  if (hn::AllFalse(d, inside)) return inside;
  const V tz = eu * (sz * az) + ev * (sz * bz) + ew * (sz * cz);
  const V inv_det = hn::Set(d, 1.0f) / det;
  *t = tz * inv_det;
  *u = ev * inv_det;
  *v = ew * inv_det;
  return hn::And(hn::And(inside, hn::Lt(hn::Abs(*t), inf)),
                 hn::And(hn::Ge(*t, tnear), hn::Le(*t, tmax)));
}

// ---- Single ray -------------------------------------------------------------------------------

/// Best hit so far of one ray: t starts at tfar, prim at kPaddingPrim (no hit).
struct SingleHit {
  float t, u, v;
  uint32_t prim;
};

/// Vector of the leaf tests that take a leaf's triangles in the lanes: a whole leaf of up to
/// 16 triangles where the target has 16 lanes. Narrower leaves take the same vector, their
/// rows read on into the next ones (the block array ends in a spare block for the last
/// leaf's) and the lanes past the triangles masked: on Zen 5, whose AVX-512 units are full
/// width, a 16-lane test costs what a 4- or 8-lane one does, and the branch on the leaf's
/// width went. Single rays traced 1.3% (blob) and 3.4% (dragon) faster on diffuse rays, 4.6%
/// on the blob's shadow rays.
using LeafRowTag = hn::CappedTag<float, kMaxLeafTriangles>;

/// One ray against a leaf's triangles, a LeafRowTag vector at a time. Closest hit:
/// updates `hit` with the reference's tie-break; any hit: returns true at the first hit.
template <bool kAny>
HWY_INLINE bool SingleLeaf(const TriBlock* blocks, uint32_t ref, const PreparedRay& r,
                           SingleHit* hit) {
  const LeafRowTag d;
  using V = hn::Vec<decltype(d)>;
  const V ox = hn::Set(d, r.org[r.kx]), oy = hn::Set(d, r.org[r.ky]), oz = hn::Set(d, r.org[r.kz]);
  const V sx = hn::Set(d, r.sx), sy = hn::Set(d, r.sy), sz = hn::Set(d, r.sz);
  const V tnear = hn::Set(d, r.tnear);
  const uint32_t count = LeafTriangleCount(ref), width = LeafLanes(ref);
  const float* base = LeafRow(blocks, ref, 0);
  const float* p0x = base + width * r.kx;
  const float* p0y = base + width * r.ky;
  const float* p0z = base + width * r.kz;
  const float* p1x = p0x + 3 * width;
  const float* p1y = p0y + 3 * width;
  const float* p1z = p0z + 3 * width;
  const float* p2x = p1x + 3 * width;
  const float* p2y = p1y + 3 * width;
  const float* p2z = p1z + 3 * width;
  for (uint32_t j = 0; j < count; j += uint32_t(hn::Lanes(d))) {
    V t, u, v;
    // Lanes past the leaf's triangles hold padding or, where a row is narrower than the
    // vector, the next rows: not triangles.
    const auto ok =
        Watertight(d, hn::FirstN(d, count - j), hn::LoadU(d, p0x + j), hn::LoadU(d, p0y + j),
                   hn::LoadU(d, p0z + j), hn::LoadU(d, p1x + j), hn::LoadU(d, p1y + j),
                   hn::LoadU(d, p1z + j), hn::LoadU(d, p2x + j), hn::LoadU(d, p2y + j),
                   hn::LoadU(d, p2z + j), ox, oy, oz, sx, sy, sz, tnear, hn::Set(d, hit->t), &t,
                   &u, &v);
    if (hn::AllFalse(d, ok)) continue;
    if constexpr (kAny) {
      return true;
    } else {
      alignas(64) float ts[kMaxFloatLanes], us[kMaxFloatLanes], vs[kMaxFloatLanes];
      hn::Store(t, d, ts);
      hn::Store(u, d, us);
      hn::Store(v, d, vs);
      for (uint32_t bits = MaskBits(d, ok); bits != 0; bits &= bits - 1) {
        const int i = __builtin_ctz(bits);
        const uint32_t prim = LeafPrim(blocks, ref, j + uint32_t(i));
        if (ts[i] < hit->t || (ts[i] == hit->t && prim < hit->prim)) {
          *hit = {ts[i], us[i], vs[i], prim};
        }
      }
    }
  }
  return false;
}

/// Vector tests SingleLeaf() makes for leaf `ref` on this target.
HWY_INLINE uint32_t SingleLeafSteps(uint32_t ref) {
  const uint32_t lanes = uint32_t(hn::Lanes(LeafRowTag()));
  return (LeafTriangleCount(ref) + lanes - 1) / lanes;
}

/// One ray as the single-ray node tests take it: reciprocals, the origin terms and tnear in
/// every lane, and the rows of WideNode::bounds that hold each axis's entry and exit planes
/// for it. kFused: slab distances as one multiply-add a plane (see OriginTerm), for rays
/// with FusedIsTight(); else the reference's (plane - origin) * (1 / d).
template <class D, bool kFused>
struct SlabRay {
  using V = hn::Vec<D>;
  V ix, iy, iz;
  V enter_x, enter_y, enter_z;  // kFused: -(o * (1 / d)) moved later; else the origin
  V exit_x, exit_y, exit_z;     // kFused: -(o * (1 / d)) moved earlier; unused otherwise
  V tnear;
  int near_x, near_y, near_z, far_x, far_y, far_z;

  SlabRay(D d, const PreparedRay& r)
      : ix(hn::Set(d, r.inv_dir[0])), iy(hn::Set(d, r.inv_dir[1])), iz(hn::Set(d, r.inv_dir[2])),
        enter_x(hn::Set(d, kFused ? -OriginTerm(r, 0, +1) : r.org[0])),
        enter_y(hn::Set(d, kFused ? -OriginTerm(r, 1, +1) : r.org[1])),
        enter_z(hn::Set(d, kFused ? -OriginTerm(r, 2, +1) : r.org[2])),
        exit_x(hn::Set(d, kFused ? -OriginTerm(r, 0, -1) : 0.0f)),
        exit_y(hn::Set(d, kFused ? -OriginTerm(r, 1, -1) : 0.0f)),
        exit_z(hn::Set(d, kFused ? -OriginTerm(r, 2, -1) : 0.0f)),
        tnear(hn::Set(d, r.tnear)),
        near_x(r.near_is_hi[0] ? 3 : 0), near_y(r.near_is_hi[1] ? 4 : 1), near_z(r.near_is_hi[2] ? 5 : 2),
        far_x(3 - near_x), far_y(5 - near_y), far_z(7 - near_z) {}

  // plane * (1 / d) - o * (1 / d) with o * (1 / d) moved away from the slab by 4 ulps (+ the
  // smallest normal, for denormal products): its rounding, and that of plane * (1 / d) where
  // the multiply-add is two operations (SSE4), then leave entry distances no later and exit
  // distances no earlier than (plane - o) * (1 / d) exactly, and the rounding left is
  // relative, as in the reference's form, which Widen() covers. One dependent operation
  // fewer per plane: +3% on diffuse rays (1M blob, AVX-512).
  static float OriginTerm(const PreparedRay& r, int axis, int side) {
    const float p = r.org[axis] * r.inv_dir[axis];
    return p + float(side) * (std::fabs(p) * 0x1.0p-22f + std::numeric_limits<float>::min());
  }

  /// Whether the fused form culls as the reference's does. Not for a zero direction
  /// component: 1 / d is infinite, plane * inf - o * inf is inf - inf, NaN, and that axis
  /// then constrains nothing (conservative, but an axis-parallel ray would visit every node
  /// the other axes allow), where (plane - o) * inf tells which side of the plane the origin
  /// is. Nor where o * (1 / d) overflows, for the same reason.
  static bool FusedIsTight(const PreparedRay& r) {
    for (int a = 0; a < 3; ++a)
      if (!(std::fabs(r.inv_dir[a]) < kInf) || !(std::fabs(r.org[a] * r.inv_dir[a]) < 0x1.0p126f)) return false;
    return true;
  }

  /// Entry (t0) and exit (t1, capped at tmax, not yet widened) distances of the ray into the
  /// boxes of children [i, i + Lanes(d)) of `node`.
  template <int N>
  HWY_INLINE void Interval(D d, const WideNode<N>& node, size_t i, V tmax, V* t0, V* t1) const {
    V t0x, t0y, t0z, t1x, t1y, t1z;
    if constexpr (kFused) {
      t0x = hn::MulAdd(hn::Load(d, node.bounds[near_x] + i), ix, enter_x);
      t0y = hn::MulAdd(hn::Load(d, node.bounds[near_y] + i), iy, enter_y);
      t0z = hn::MulAdd(hn::Load(d, node.bounds[near_z] + i), iz, enter_z);
      t1x = hn::MulAdd(hn::Load(d, node.bounds[far_x] + i), ix, exit_x);
      t1y = hn::MulAdd(hn::Load(d, node.bounds[far_y] + i), iy, exit_y);
      t1z = hn::MulAdd(hn::Load(d, node.bounds[far_z] + i), iz, exit_z);
    } else {
      t0x = (hn::Load(d, node.bounds[near_x] + i) - enter_x) * ix;
      t0y = (hn::Load(d, node.bounds[near_y] + i) - enter_y) * iy;
      t0z = (hn::Load(d, node.bounds[near_z] + i) - enter_z) * iz;
      t1x = (hn::Load(d, node.bounds[far_x] + i) - enter_x) * ix;
      t1y = (hn::Load(d, node.bounds[far_y] + i) - enter_y) * iy;
      t1z = (hn::Load(d, node.bounds[far_z] + i) - enter_z) * iz;
    }
    // Max/Min(slab, acc) return acc when the slab is NaN (0 * inf: origin on the plane,
    // direction parallel to it) on every target, so such a slab constrains nothing.
    *t0 = hn::Max(t0z, hn::Max(t0y, hn::Max(t0x, tnear)));
    *t1 = hn::Min(t1z, hn::Min(t1y, hn::Min(t1x, tmax)));
  }
};

/// A single ray in the subtree under `start` when a node's N boxes fill one vector: the hit
/// children are pushed in the node's order for the ray's octant (farthest first,
/// WideNode::order), compressed into the stack as one vector each for their references and
/// entry distances, and the top is popped. No branch depends on how many children were
/// hit, nor on their distances. Closest hit: updates `hit`, returns false; any hit: returns
/// whether something is hit.
template <int N, bool kAny, bool kFused>
HWY_NOINLINE bool SingleInOctantOrder(const WideNode<N>* nodes, const TriBlock* blocks,
                                      uint32_t start, const PreparedRay& r, SingleHit* hit) {
  const hn::CappedTag<float, N> d;
  const hn::RebindToUnsigned<decltype(d)> du;
  const hn::Rebind<uint8_t, decltype(d)> d8;
  using V = hn::Vec<decltype(d)>;
  const SlabRay<decltype(d), kFused> slabs(d, r);
  const OctantOrder octant = OctantOrderOf(r.near_is_hi);

  // A push stores a whole vector at the top; the capacity bound leaves room for it.
  alignas(64) uint32_t stack_ref[StackCapacity(N, kWideMaxDepth)];
  alignas(64) float stack_dist[StackCapacity(N, kWideMaxDepth)];
  size_t size = 0;
  uint32_t current = start;
  while (true) {
    if (!IsLeafRef(current)) {
      const WideNode<N>& node = nodes[current];
      V t0, t1;
      slabs.Interval(d, node, 0, hn::Set(d, hit->t), &t0, &t1);
      if constexpr (kAny) {
        // Any hit needs no order (the octant's nearest-first measured no faster): slot
        // order, the highest hit slot popped first.
        const auto hits = hn::Le(t0, Widen(d, t1));
        const auto refs = hn::Load(du, node.child);
        hn::StoreU(hn::Compress(refs, hn::RebindMask(du, hits)), du, stack_ref + size);
        PrefetchLeafChildren(du, node, refs, hn::RebindMask(du, hits), blocks);
        size += hn::CountTrue(d, hits);
      } else {
        auto slots = hn::PromoteTo(du, hn::LoadU(d8, node.order[octant.list]));
        if (octant.backwards) slots = hn::Reverse(du, slots);
        const auto by_order = hn::IndicesFromVec(d, slots);
        const V entry = hn::TableLookupLanes(t0, by_order);
        const V exit = Widen(d, t1);
        const auto hits = hn::Le(entry, hn::TableLookupLanes(exit, by_order));
        const auto children = hn::Load(du, node.child);
        const auto refs = hn::TableLookupLanes(children, hn::IndicesFromVec(du, slots));
        hn::StoreU(hn::Compress(refs, hn::RebindMask(du, hits)), du, stack_ref + size);
        // The prefetch takes the hits in slot order, as the node stores its children.
        PrefetchLeafChildren(du, node, children, hn::RebindMask(du, hn::Le(t0, exit)), blocks);
        hn::StoreU(hn::Compress(entry, hits), d, stack_dist + size);
        size += hn::CountTrue(d, hits);
      }
    } else if (SingleLeaf<kAny>(blocks, current, r, hit)) {
      return true;  // any hit
    }
    if constexpr (kAny) {
      if (size == 0) return false;
      current = stack_ref[--size];
    } else {
      // Pop the nearest pending child the closest hit has not ruled out since it was pushed.
      const float cull = WidenScalar(hit->t);
      do {
        if (size == 0) return false;
        --size;
      } while (stack_dist[size] > cull);
      current = stack_ref[size];
    }
  }
}

/// Single-ray traversal of the subtree under `start` (a node or a leaf reference). The
/// walk goes to SingleInOctantOrder when a node's boxes fill one vector
/// (N <= L); otherwise each node's N child boxes are tested N / L vectors at a time and hit
/// children are visited nearest first by entry distance (closest hit) or in slot order (any
/// hit). The rest wait on a stack that an ordered descent bounds by
/// kWideMaxDepth * (N - 1) + N entries.
template <int N, bool kAny>
HWY_NOINLINE bool SingleTraverse(const WideNode<N>* nodes, const TriBlock* blocks, uint32_t start,
                                 const PreparedRay& r, SingleHit* hit) {
  const hn::CappedTag<float, N> d;
  if constexpr (hn::MaxLanes(d) >= size_t(N)) {
    return SlabRay<decltype(d), true>::FusedIsTight(r)
               ? SingleInOctantOrder<N, kAny, true>(nodes, blocks, start, r, hit)
               : SingleInOctantOrder<N, kAny, false>(nodes, blocks, start, r, hit);
  }
  using V = hn::Vec<decltype(d)>;
  const SlabRay<decltype(d), false> slabs(d, r);

  struct Entry {
    uint32_t ref;
    float dist;  // where the ray enters the child's box
  };
  Entry stack[StackCapacity(N, kWideMaxDepth)];
  int size = 0;
  alignas(64) float entry[N];
  uint32_t current = start;
  while (true) {
    if (!IsLeafRef(current)) {
      const WideNode<N>& node = nodes[current];
      const V tmax = hn::Set(d, hit->t);
      uint32_t hit_bits = 0;
      for (size_t i = 0; i < size_t(N); i += hn::Lanes(d)) {
        V t0, t1;
        slabs.Interval(d, node, i, tmax, &t0, &t1);
        hit_bits |= MaskBits(d, hn::Le(t0, Widen(d, t1))) << i;
        hn::Store(t0, d, entry + i);
      }
      // The hit children by their bits, not a compressing store: AVX-512's compress to
      // memory is microcoded on AMD Zen 4, and the scalar walk over two or three set bits
      // costs less than any vector shuffle.
      if (hit_bits != 0) {
        const int first = __builtin_ctz(hit_bits);
        hit_bits &= hit_bits - 1;
        if (hit_bits == 0) {
          current = node.child[first];
          continue;
        }
        if constexpr (kAny) {
          for (; hit_bits != 0; hit_bits &= hit_bits - 1) {
            const int j = __builtin_ctz(hit_bits);
            PrefetchChild(nodes, blocks, node.child[j]);
            stack[size++] = {node.child[j], 0.0f};
          }
          current = node.child[first];
          continue;
        } else {
          // Push the hit children farthest first: an insertion sort into the stack's top,
          // so the nearest ends up on top and is popped right away.
          const int base = size;
          PrefetchChild(nodes, blocks, node.child[first]);
          stack[size++] = {node.child[first], entry[first]};
          for (; hit_bits != 0; hit_bits &= hit_bits - 1) {
            const int j = __builtin_ctz(hit_bits);
            const Entry e{node.child[j], entry[j]};
            PrefetchChild(nodes, blocks, e.ref);
            int b = size++;
            for (; b > base && stack[b - 1].dist < e.dist; --b) stack[b] = stack[b - 1];
            stack[b] = e;
          }
          current = stack[--size].ref;
          continue;
        }
      }
    } else if (SingleLeaf<kAny>(blocks, current, r, hit)) {
      return true;  // any hit
    }
    // Pop the nearest pending child the closest hit has not ruled out since it was pushed.
    if constexpr (kAny) {
      if (size == 0) return false;
      current = stack[--size].ref;
    } else {
      const float cull = WidenScalar(hit->t);
      do {
        if (size == 0) return false;
        --size;
      } while (stack[size].dist > cull);
      current = stack[size].ref;
    }
  }
}

// ---- Packets ---------------------------------------------------------------------------------

/// (kx, ky, kz) of each shear class (simd_detail::ShearClass()).
inline constexpr int kShearAxes[6][3] = {{1, 2, 0}, {2, 1, 0}, {2, 0, 1},
                                         {0, 2, 1}, {0, 1, 2}, {1, 0, 2}};

/// K rays with what the packet tests precompute for them, one array per quantity so a
/// chunk of lanes is one aligned load. Lanes past the batch's end and invalid rays are
/// inactive: their t is NaN, which every interval test fails. Cache lines: each array of a
/// 16-ray packet is one line, about 1.3 KiB in all, which stays in L1 for the packet's walk.
template <int K>
struct alignas(64) Packet {
  // Slab test.
  float ox[K], oy[K], oz[K];
  float ix[K], iy[K], iz[K];
  float tnear[K];
  // Triangle test: the origin in each ray's own shear frame, the shear and its class.
  float px[K], py[K], pz[K];
  float sx[K], sy[K], sz[K];
  int32_t shear_class[K];
  // Best hit so far: t starts at tfar; NaN once an any-hit ray is done, or if it is invalid.
  float t[K], u[K], v[K];
  uint32_t prim[K];
  uint32_t valid, occluded, classes;  // bit per lane; bit per shear class in use
  // Direction signs (bit a set: axis a negative) shared by all valid rays, or kMixedOctants.
  uint32_t octant;
  // The packet's frustum for the interval pre-test of a node's children (one-octant packets
  // with finite reciprocals only, else `frustum` is false): per axis the origin extreme that
  // bounds entry distances from below (entry_org) and exit distances from above (exit_org),
  // the two extreme reciprocals, and the smallest tnear.
  bool frustum;
  float entry_org[3], exit_org[3], inv_lo[3], inv_hi[3];
  float frustum_tnear;
  float frustum_tfar;  // largest best t of a valid ray: shrinks as closest hits are found
};

inline constexpr uint32_t kMixedOctants = 8;

/// One ray of a packet as SingleTraverse and SingleLeaf take it (for the lanes the hybrid
/// and sparse-leaf paths hand over to single-ray code).
template <int K>
HWY_INLINE PreparedRay RayOfLane(const Packet<K>& p, int l) {
  PreparedRay r;
  r.org[0] = p.ox[l];
  r.org[1] = p.oy[l];
  r.org[2] = p.oz[l];
  r.inv_dir[0] = p.ix[l];
  r.inv_dir[1] = p.iy[l];
  r.inv_dir[2] = p.iz[l];
  for (int a = 0; a < 3; ++a) r.near_is_hi[a] = std::signbit(r.inv_dir[a]) ? 1 : 0;
  const int cls = p.shear_class[l];
  r.kx = kShearAxes[cls][0];
  r.ky = kShearAxes[cls][1];
  r.kz = kShearAxes[cls][2];
  r.sx = p.sx[l];
  r.sy = p.sy[l];
  r.sz = p.sz[l];
  r.tnear = p.tnear[l];
  r.tfar = p.t[l];
  return r;
}

/// Rays [begin, begin + K) of `rays` (fewer at the end: the rest are invalid lanes) into
/// `p`, with simd_detail::PrepareRay()'s checks and arithmetic done K lanes at a time; the
/// divisions are the same IEEE ones, so the shear and reciprocals match the scalar set-up
/// bit for bit.
template <int K>
HWY_INLINE void LoadPacket(const RaySpans& rays, size_t begin, Packet<K>* p) {
  const hn::CappedTag<float, K> d;
  const hn::RebindToSigned<decltype(d)> di;
  const hn::RebindToUnsigned<decltype(d)> du;
  using V = hn::Vec<decltype(d)>;
  const size_t lanes = hn::Lanes(d);
  // A short last packet reads from a copy padded with invalid rays (tfar < tnear).
  alignas(64) float pad[8][K];
  const float* src[8] = {rays.ox + begin, rays.oy + begin, rays.oz + begin,    rays.dx + begin,
                         rays.dy + begin, rays.dz + begin, rays.tnear + begin, rays.tfar + begin};
  if (begin + K > rays.count) {
    const size_t n = rays.count - begin;
    for (int k = 0; k < 8; ++k) {
      for (size_t l = 0; l < size_t(K); ++l) pad[k][l] = l < n ? src[k][l] : (k == 6 ? 1.0f : 0.0f);
      src[k] = pad[k];
    }
  }
  const V zero = hn::Zero(d), inf = hn::Set(d, kInf), one = hn::Set(d, 1.0f);
  p->valid = p->occluded = p->classes = 0;
  uint32_t neg_any[3] = {0, 0, 0}, pos_any[3] = {0, 0, 0};
  for (size_t c = 0; c < size_t(K); c += lanes) {
    const V ox = hn::LoadU(d, src[0] + c), oy = hn::LoadU(d, src[1] + c),
            oz = hn::LoadU(d, src[2] + c);
    // Denormal direction components flushed to zero, sign kept, as the scalar PrepareRay does.
    const V min_normal = hn::Set(d, std::numeric_limits<float>::min());
    const auto flush = [&](V v) { return hn::IfThenElse(hn::Lt(hn::Abs(v), min_normal), hn::CopySign(zero, v), v); };
    const V dx0 = flush(hn::LoadU(d, src[3] + c)), dy0 = flush(hn::LoadU(d, src[4] + c)),
            dz0 = flush(hn::LoadU(d, src[5] + c));
    // And components negligible against the largest, as the scalar PrepareRay does.
    const V negligible = hn::Mul(hn::Max(hn::Abs(dx0), hn::Max(hn::Abs(dy0), hn::Abs(dz0))),
                                 hn::Set(d, kNegligibleSlope));
    const auto flush_negligible = [&](V v) {
      return hn::IfThenElse(hn::Lt(hn::Abs(v), negligible), hn::CopySign(zero, v), v);
    };
    const V dx = flush_negligible(dx0), dy = flush_negligible(dy0), dz = flush_negligible(dz0);
    const V tnear = hn::LoadU(d, src[6] + c), tfar = hn::LoadU(d, src[7] + c);
    const V ax = hn::Abs(dx), ay = hn::Abs(dy), az = hn::Abs(dz);
    auto valid = hn::Ge(tfar, tnear);
    valid = hn::And(valid, hn::And(hn::Lt(hn::Abs(ox), inf),
                                   hn::And(hn::Lt(hn::Abs(oy), inf), hn::Lt(hn::Abs(oz), inf))));
    valid = hn::And(valid, hn::And(hn::Lt(ax, inf), hn::And(hn::Lt(ay, inf), hn::Lt(az, inf))));
    valid = hn::And(
        valid, hn::Not(hn::And(hn::Eq(ax, zero), hn::And(hn::Eq(ay, zero), hn::Eq(az, zero)))));
    // Dominant axis as the reference picks it: x on ties with y or z, then y over z.
    const auto kz_x = hn::And(hn::Ge(ax, ay), hn::Ge(ax, az));
    const auto kz_y = hn::AndNot(kz_x, hn::Ge(ay, az));
    // kx = (kz + 1) % 3, ky = (kz + 2) % 3, swapped when d[kz] < 0 to keep the winding.
    const V dkz = hn::IfThenElse(kz_x, dx, hn::IfThenElse(kz_y, dy, dz));
    const V okz = hn::IfThenElse(kz_x, ox, hn::IfThenElse(kz_y, oy, oz));
    V dkx = hn::IfThenElse(kz_x, dy, hn::IfThenElse(kz_y, dz, dx));
    V okx = hn::IfThenElse(kz_x, oy, hn::IfThenElse(kz_y, oz, ox));
    V dky = hn::IfThenElse(kz_x, dz, hn::IfThenElse(kz_y, dx, dy));
    V oky = hn::IfThenElse(kz_x, oz, hn::IfThenElse(kz_y, ox, oy));
    const auto swap = hn::Lt(dkz, zero);
    const V tdx = dkx, tox = okx;
    dkx = hn::IfThenElse(swap, dky, dkx);
    okx = hn::IfThenElse(swap, oky, okx);
    dky = hn::IfThenElse(swap, tdx, dky);
    oky = hn::IfThenElse(swap, tox, oky);
    const auto vi = hn::RebindMask(di, valid);
    const auto cls = hn::Add(
        hn::IfThenElseZero(hn::RebindMask(di, swap), hn::Set(di, 1)),
        hn::IfThenElse(hn::RebindMask(di, kz_x), hn::Zero(di),
                       hn::IfThenElse(hn::RebindMask(di, kz_y), hn::Set(di, 2), hn::Set(di, 4))));
    // Invalid lanes get harmless stand-ins: NaN t keeps them out of every test.
    hn::Store(hn::IfThenElse(valid, ox, zero), d, p->ox + c);
    hn::Store(hn::IfThenElse(valid, oy, zero), d, p->oy + c);
    hn::Store(hn::IfThenElse(valid, oz, zero), d, p->oz + c);
    hn::Store(hn::IfThenElse(valid, one / dx, one), d, p->ix + c);
    hn::Store(hn::IfThenElse(valid, one / dy, one), d, p->iy + c);
    hn::Store(hn::IfThenElse(valid, one / dz, one), d, p->iz + c);
    hn::Store(hn::IfThenElse(valid, tnear, zero), d, p->tnear + c);
    hn::Store(hn::IfThenElse(valid, okx, zero), d, p->px + c);
    hn::Store(hn::IfThenElse(valid, oky, zero), d, p->py + c);
    hn::Store(hn::IfThenElse(valid, okz, zero), d, p->pz + c);
    hn::Store(hn::IfThenElse(valid, dkx / dkz, zero), d, p->sx + c);
    hn::Store(hn::IfThenElse(valid, dky / dkz, zero), d, p->sy + c);
    hn::Store(hn::IfThenElse(valid, one / dkz, one), d, p->sz + c);
    hn::Store(hn::IfThenElseZero(vi, cls), di, p->shear_class + c);
    hn::Store(hn::IfThenElse(valid, tfar, hn::Set(d, kNaN)), d, p->t + c);
    hn::Store(zero, d, p->u + c);
    hn::Store(zero, d, p->v + c);
    hn::Store(hn::Set(du, kPaddingPrim), du, p->prim + c);
    p->valid |= MaskBits(d, valid) << c;
    for (int k = 0; k < 6; ++k) {
      if (!hn::AllFalse(di, hn::And(vi, hn::Eq(cls, hn::Set(di, k))))) p->classes |= 1u << k;
    }
    // Signs by the sign bit, as the reference's std::signbit (-0 counts as negative).
    const V dirs[3] = {dx, dy, dz};
    for (int a = 0; a < 3; ++a) {
      const auto negative = hn::MaskFromVec(hn::BroadcastSignBit(hn::BitCast(di, dirs[a])));
      neg_any[a] |= MaskBits(d, hn::And(valid, hn::RebindMask(d, negative)));
      pos_any[a] |= MaskBits(d, hn::AndNot(hn::RebindMask(d, negative), valid));
    }
  }
  p->octant = 0;
  for (int a = 0; a < 3; ++a) {
    if (neg_any[a] && pos_any[a]) p->octant = kMixedOctants;
    if (p->octant != kMixedOctants && neg_any[a]) p->octant |= 1u << a;
  }
  p->frustum = p->octant != kMixedOctants && p->valid != 0;
  if (!p->frustum) return;
  // The frustum: extremes over the valid lanes.
  float org_lo[3] = {kInf, kInf, kInf}, org_hi[3] = {-kInf, -kInf, -kInf};
  float inv_lo[3] = {kInf, kInf, kInf}, inv_hi[3] = {-kInf, -kInf, -kInf};
  float tnear_lo = kInf, tfar_hi = -kInf;
  const float* orgs[3] = {p->ox, p->oy, p->oz};
  const float* invs[3] = {p->ix, p->iy, p->iz};
  for (size_t c = 0; c < size_t(K); c += lanes) {
    const auto valid = hn::RebindMask(
        d, hn::Ne(hn::And(hn::Set(du, p->valid >> c), hn::Set(du, 1u) << hn::Iota(du, 0)),
                  hn::Zero(du)));
    for (int a = 0; a < 3; ++a) {
      const V o = hn::Load(d, orgs[a] + c), i = hn::Load(d, invs[a] + c);
      org_lo[a] =
          std::min(org_lo[a], hn::GetLane(hn::MinOfLanes(d, hn::IfThenElse(valid, o, inf))));
      org_hi[a] = std::max(org_hi[a],
                           hn::GetLane(hn::MaxOfLanes(d, hn::IfThenElse(valid, o, hn::Neg(inf)))));
      inv_lo[a] =
          std::min(inv_lo[a], hn::GetLane(hn::MinOfLanes(d, hn::IfThenElse(valid, i, inf))));
      inv_hi[a] = std::max(inv_hi[a],
                           hn::GetLane(hn::MaxOfLanes(d, hn::IfThenElse(valid, i, hn::Neg(inf)))));
    }
    tnear_lo = std::min(tnear_lo, hn::GetLane(hn::MinOfLanes(
                                      d, hn::IfThenElse(valid, hn::Load(d, p->tnear + c), inf))));
    tfar_hi = std::max(
        tfar_hi,
        hn::GetLane(hn::MaxOfLanes(d, hn::IfThenElse(valid, hn::Load(d, p->t + c), hn::Neg(inf)))));
  }
  for (int a = 0; a < 3; ++a) {
    // A zero direction component (infinite reciprocal) would turn the interval products
    // into NaN: such packets skip the pre-test.
    if (!(std::fabs(inv_lo[a]) < kInf && std::fabs(inv_hi[a]) < kInf)) p->frustum = false;
    const bool negative = (p->octant >> a) & 1;
    // Entry through the near plane P: (P - o) * inv is smallest for the origin farthest
    // along the direction; exit through the far plane is largest for the one least far.
    p->entry_org[a] = negative ? org_lo[a] : org_hi[a];
    p->exit_org[a] = negative ? org_hi[a] : org_lo[a];
    p->inv_lo[a] = inv_lo[a];
    p->inv_hi[a] = inv_hi[a];
  }
  p->frustum_tnear = tnear_lo;
  p->frustum_tfar = tfar_hi;
}

/// The packet against each triangle of a leaf named in `triangles` (bit k: triangle k) in
/// turn, the rays in the lanes: once per shear
/// class its rays use (one, for coherent rays), each triangle's corners broadcast in that
/// class's axis order. `dist` holds each ray's entry distance into the leaf (NaN: it did
/// not enter); chunks of lanes that no ray needs are skipped.
template <int K, bool kAny>
HWY_INLINE void PacketLeaf(const TriBlock* blocks, uint32_t ref, uint32_t triangles, const float* dist,
                           Packet<K>* p) {
  const hn::CappedTag<float, K> d;
  const hn::RebindToUnsigned<decltype(d)> du;
  const hn::RebindToSigned<decltype(d)> di;
  using V = hn::Vec<decltype(d)>;
  const size_t lanes = hn::Lanes(d);
  const bool one_class = (p->classes & (p->classes - 1)) == 0;
  const uint32_t width = LeafLanes(ref);
  const float* rows = LeafRow(blocks, ref, 0);
  for (; triangles != 0; triangles &= triangles - 1) {
    const uint32_t k = uint32_t(__builtin_ctz(triangles));
    const uint32_t prim = LeafPrim(blocks, ref, k);
    for (uint32_t classes = p->classes; classes != 0; classes &= classes - 1) {
      const int cls = __builtin_ctz(classes);
      const float* cx = rows + width * kShearAxes[cls][0] + k;
      const float* cy = rows + width * kShearAxes[cls][1] + k;
      const float* cz = rows + width * kShearAxes[cls][2] + k;
      const V p0x = hn::Set(d, cx[0]), p0y = hn::Set(d, cy[0]), p0z = hn::Set(d, cz[0]);
      const V p1x = hn::Set(d, cx[3 * width]), p1y = hn::Set(d, cy[3 * width]),
              p1z = hn::Set(d, cz[3 * width]);
      const V p2x = hn::Set(d, cx[6 * width]), p2y = hn::Set(d, cy[6 * width]),
              p2z = hn::Set(d, cz[6 * width]);
      for (size_t c = 0; c < size_t(K); c += lanes) {
        const V best = hn::Load(d, p->t + c);
        auto active = hn::Le(hn::Load(d, dist + c), Widen(d, best));
        if (!one_class) {
          active = hn::And(active, hn::RebindMask(d, hn::Eq(hn::Load(di, p->shear_class + c),
                                                            hn::Set(di, cls))));
        }
        if (hn::AllFalse(d, active)) continue;
        V t, u, v;
        const auto ok = Watertight(d, active, p0x, p0y, p0z, p1x, p1y, p1z, p2x, p2y, p2z,
                                   hn::Load(d, p->px + c), hn::Load(d, p->py + c),
                                   hn::Load(d, p->pz + c), hn::Load(d, p->sx + c),
                                   hn::Load(d, p->sy + c), hn::Load(d, p->sz + c),
                                   hn::Load(d, p->tnear + c), best, &t, &u, &v);
        if (hn::AllFalse(d, ok)) continue;
        if constexpr (kAny) {
          hn::Store(hn::IfThenElse(ok, hn::Set(d, kNaN), best), d, p->t + c);
          p->occluded |= MaskBits(d, ok) << c;
        } else {
          const auto closer = hn::And(ok, hn::Lt(t, best));
          hn::Store(hn::IfThenElse(closer, t, best), d, p->t + c);
          hn::Store(hn::IfThenElse(closer, u, hn::Load(d, p->u + c)), d, p->u + c);
          hn::Store(hn::IfThenElse(closer, v, hn::Load(d, p->v + c)), d, p->v + c);
          hn::Store(hn::IfThenElse(hn::RebindMask(du, closer), hn::Set(du, prim),
                                   hn::Load(du, p->prim + c)),
                    du, p->prim + c);
          // A hit at exactly the best t so far: the lower primitive id wins, as in the
          // reference. Rare enough for lane-by-lane code.
          const auto tie = hn::And(ok, hn::Eq(t, best));
          if (HWY_UNLIKELY(!hn::AllFalse(d, tie))) {
            alignas(64) float us[kMaxFloatLanes], vs[kMaxFloatLanes];
            hn::Store(u, d, us);
            hn::Store(v, d, vs);
            for (uint32_t bits = MaskBits(d, tie); bits != 0; bits &= bits - 1) {
              const int i = __builtin_ctz(bits);
              if (prim < p->prim[c + i]) {
                p->u[c + i] = us[i];
                p->v[c + i] = vs[i];
                p->prim[c + i] = prim;
              }
            }
          }
        }
      }
    }
    if (kAny && p->occluded == p->valid) return;
  }
}

/// Bits of the children of `node` that the packet's frustum may enter: the slab test of
/// Wald et al. 2001 with interval arithmetic over the packet's origins and reciprocals
/// (every ray's entry distance is at least the smallest product, its exit at most the
/// largest), all N children in the lanes as for a single ray. Widened twice as much as the
/// per-ray test, so it never rejects a child the per-ray test would accept for a true hit.
template <int N, int K>
HWY_INLINE uint32_t FrustumChildren(const WideNode<N>& node, int near_x, int near_y, int near_z,
                                    const Packet<K>& p) {
  const hn::CappedTag<float, N> d;
  using V = hn::Vec<decltype(d)>;
  const int far_x = 3 - near_x, far_y = 5 - near_y, far_z = 7 - near_z;
  const V ex = hn::Set(d, p.entry_org[0]), ey = hn::Set(d, p.entry_org[1]),
          ez = hn::Set(d, p.entry_org[2]);
  const V fx = hn::Set(d, p.exit_org[0]), fy = hn::Set(d, p.exit_org[1]),
          fz = hn::Set(d, p.exit_org[2]);
  const V ax = hn::Set(d, p.inv_lo[0]), ay = hn::Set(d, p.inv_lo[1]), az = hn::Set(d, p.inv_lo[2]);
  const V bx = hn::Set(d, p.inv_hi[0]), by = hn::Set(d, p.inv_hi[1]), bz = hn::Set(d, p.inv_hi[2]);
  const V tnear = hn::Set(d, p.frustum_tnear), tfar = hn::Set(d, p.frustum_tfar);
  const V widen = hn::Set(d, 2.0f * kWidenRelative);
  uint32_t bits = 0;
  for (size_t i = 0; i < size_t(N); i += hn::Lanes(d)) {
    const V nx = hn::Load(d, node.bounds[near_x] + i) - ex;
    const V ny = hn::Load(d, node.bounds[near_y] + i) - ey;
    const V nz = hn::Load(d, node.bounds[near_z] + i) - ez;
    const V gx = hn::Load(d, node.bounds[far_x] + i) - fx;
    const V gy = hn::Load(d, node.bounds[far_y] + i) - fy;
    const V gz = hn::Load(d, node.bounds[far_z] + i) - fz;
    const V t0 =
        hn::Max(hn::Min(nz * az, nz * bz),
                hn::Max(hn::Min(ny * ay, ny * by), hn::Max(hn::Min(nx * ax, nx * bx), tnear)));
    const V t1 =
        hn::Min(hn::Max(gz * az, gz * bz),
                hn::Min(hn::Max(gy * ay, gy * by), hn::Min(hn::Max(gx * ax, gx * bx), tfar)));
    bits |= MaskBits(d, hn::Le(t0, hn::MulAdd(hn::Abs(t1), widen, t1))) << i;
  }
  return bits;
}

/// Bits of the triangles of leaf `ref` whose bounding boxes the packet's frustum may enter,
/// a LeafRowTag vector at a time: FrustumChildren's interval test on each triangle's box,
/// so a coherent packet (a pixel's camera rays) runs the per-ray test on the one or two
/// triangles it can hit instead of the whole leaf. As conservative as the node test: a box
/// holds its triangle, and the node boxes above hold the box.
template <int K>
HWY_INLINE uint32_t FrustumTriangles(const TriBlock* blocks, uint32_t ref, uint32_t octant,
                                     const Packet<K>& p) {
  const LeafRowTag d;
  using V = hn::Vec<decltype(d)>;
  const uint32_t count = LeafTriangleCount(ref), width = LeafLanes(ref);
  const float* rows = LeafRow(blocks, ref, 0);
  const V tnear = hn::Set(d, p.frustum_tnear), tfar = hn::Set(d, p.frustum_tfar);
  const V widen = hn::Set(d, 2.0f * kWidenRelative);
  uint32_t bits = 0;
  for (uint32_t j = 0; j < count; j += uint32_t(hn::Lanes(d))) {
    V t0 = tnear, t1 = tfar;
    for (int a = 0; a < 3; ++a) {
      const V c0 = hn::LoadU(d, rows + size_t(a) * width + j);
      const V c1 = hn::LoadU(d, rows + size_t(3 + a) * width + j);
      const V c2 = hn::LoadU(d, rows + size_t(6 + a) * width + j);
      const V lo = hn::Min(c0, hn::Min(c1, c2)), hi = hn::Max(c0, hn::Max(c1, c2));
      const bool negative = (octant >> a) & 1;
      const V n = hn::Sub(negative ? hi : lo, hn::Set(d, p.entry_org[a]));
      const V f = hn::Sub(negative ? lo : hi, hn::Set(d, p.exit_org[a]));
      const V ia = hn::Set(d, p.inv_lo[a]), ib = hn::Set(d, p.inv_hi[a]);
      t0 = hn::Max(hn::Min(hn::Mul(n, ia), hn::Mul(n, ib)), t0);
      t1 = hn::Min(hn::Max(hn::Mul(f, ia), hn::Mul(f, ib)), t1);
    }
    // Lanes past the triangles hold padding (NaN corners, whose boxes fail anyway) or the
    // next rows.
    const auto enter =
        hn::And(hn::FirstN(d, count - j), hn::Le(t0, hn::MulAdd(hn::Abs(t1), widen, t1)));
    bits |= MaskBits(d, enter) << j;
  }
  return bits;
}

/// The leaf for each of the `active` rays alone, its triangles in the lanes (SingleLeaf):
/// for leaves that few of the packet's rays reach.
template <int K, bool kAny>
HWY_INLINE void SparseLeaf(const TriBlock* blocks, uint32_t ref, uint32_t active, Packet<K>* p) {
  for (; active != 0; active &= active - 1) {
    const int l = __builtin_ctz(active);
    SingleHit hit{p->t[l], p->u[l], p->v[l], p->prim[l]};
    const bool any = SingleLeaf<kAny>(blocks, ref, RayOfLane(*p, l), &hit);
    if constexpr (kAny) {
      if (any) {
        p->t[l] = kNaN;
        p->occluded |= 1u << l;
      }
    } else {
      p->t[l] = hit.t;
      p->u[l] = hit.u;
      p->v[l] = hit.v;
      p->prim[l] = hit.prim;
    }
  }
}

/// Packet traversal (after Embree's BVHNIntersectorKHybrid): a stack entry is a node and
/// every ray's entry distance into it (NaN for rays that miss it), so a ray drops out of a
/// subtree as soon as its own closest hit is nearer than its entry. At an interior node the
/// packet's frustum first culls children no ray can enter (FrustumChildren: three in four
/// on primary rays), each remaining child box is tested against all K rays, and the hit
/// children are pushed farthest first by their nearest ray's entry. A leaf is tested one
/// triangle against all rays at a time, or one ray against all triangles at a time when few
/// rays reach it (SparseLeaf). kHybrid: a node that at most `switch_threshold` rays still
/// need is finished by single-ray traversal of each of them, which wastes no lanes on
/// incoherent rays deeper in the tree. kOneOctant: all rays' directions have the same signs,
/// so each axis's entry and exit planes are chosen once for the packet (as for single
/// rays), not per lane, and the frustum exists.
template <int N, int K, bool kAny, bool kHybrid, bool kOneOctant>
HWY_NOINLINE void PacketTraverse(const WideNode<N>* nodes, const TriBlock* blocks, uint32_t root,
                                 int switch_threshold, Packet<K>* p) {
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
          SingleHit hit{p->t[l], p->u[l], p->v[l], p->prim[l]};
          const bool any = SingleTraverse<N, kAny>(nodes, blocks, ref, RayOfLane(*p, l), &hit);
          if constexpr (kAny) {
            if (any) {
              p->t[l] = kNaN;
              p->occluded |= 1u << l;
            }
          } else {
            p->t[l] = hit.t;
            p->u[l] = hit.u;
            p->v[l] = hit.v;
            p->prim[l] = hit.prim;
          }
        }
        if (kAny && p->occluded == p->valid) return;
        continue;
      }
    }

    if (IsLeafRef(ref)) {
      const uint32_t count = LeafTriangleCount(ref);
      uint32_t triangles = count >= 32 ? ~0u : (1u << count) - 1;
      if constexpr (kOneOctant) {
        if (p->frustum) {
          triangles = FrustumTriangles(blocks, ref, octant, *p);
          if (triangles == 0) continue;
        }
      }
      // Vector tests either way: per ray, one per vector of the leaf's rows; per triangle,
      // one per vector of the packet's lanes.
      if (uint32_t(__builtin_popcount(active_bits)) * SingleLeafSteps(ref) <
          uint32_t(__builtin_popcount(triangles)) * uint32_t(size_t(K) / lanes)) {
        // Few rays left: one vector test per ray and block beats one per triangle.
        SparseLeaf<K, kAny>(blocks, ref, active_bits, p);
      } else {
        PacketLeaf<K, kAny>(blocks, ref, triangles, dist, p);
      }
      if constexpr (kAny) {
        if (p->occluded == p->valid) return;
      } else if (kOneOctant && p->frustum) {
        float tfar = -kInf;
        for (uint32_t bits = p->valid; bits != 0; bits &= bits - 1) {
          tfar = std::max(tfar, p->t[__builtin_ctz(bits)]);
        }
        p->frustum_tfar = tfar;
      }
      continue;
    }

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

template <int N, bool kAny>
void SingleBatch(const simd_detail::TraceRequest& q) {
  const auto* nodes = static_cast<const WideNode<N>*>(q.bvh.nodes);
  // Rays are set up 16 at a time in vectors (the scalar PrepareRay's numbers, bit for bit),
  // then traced one by one: the set-up's divisions and branches cost as much as the walk
  // itself on a small mesh.
  constexpr int kSetUp = 16;
  Packet<kSetUp> p;
  for (size_t begin = 0; begin < q.rays.count; begin += kSetUp) {
    LoadPacket(q.rays, begin, &p);
    const size_t n = std::min<size_t>(kSetUp, q.rays.count - begin);
    for (size_t l = 0; l < n; ++l) {
      const size_t i = begin + l;
      const bool valid = (p.valid >> l & 1u) != 0;
      SingleHit hit{kInf, 0.0f, 0.0f, kPaddingPrim};
      PreparedRay r;
      if (valid) {
        r = RayOfLane(p, int(l));
        hit.t = r.tfar;
      }
      if constexpr (kAny) {
        q.occluded[i] =
            valid && SingleTraverse<N, true>(nodes, q.bvh.blocks, q.bvh.root, r, &hit) ? 1 : 0;
      } else {
        if (valid) SingleTraverse<N, false>(nodes, q.bvh.blocks, q.bvh.root, r, &hit);
        const bool found = hit.prim != kPaddingPrim;
        q.hits.t[i] = found ? hit.t : kInf;
        q.hits.u[i] = found ? hit.u : 0.0f;
        q.hits.v[i] = found ? hit.v : 0.0f;
        q.hits.prim[i] = hit.prim;
      }
    }
  }
}

template <int N, int K, bool kAny, bool kHybrid>
void PacketBatch(const simd_detail::TraceRequest& q) {
  const auto* nodes = static_cast<const WideNode<N>*>(q.bvh.nodes);
  Packet<K> p;
  for (size_t begin = 0; begin < q.rays.count; begin += K) {
    LoadPacket(q.rays, begin, &p);
    // The hybrid kernel takes rays that point different ways, or cannot be bounded by a
    // frustum, for incoherent ones: it walks them one at a time from the root.
    const int threshold = kHybrid && !p.frustum ? K : q.switch_threshold;
    if (p.octant != kMixedOctants) {
      PacketTraverse<N, K, kAny, kHybrid, true>(nodes, q.bvh.blocks, q.bvh.root, threshold, &p);
    } else if (p.valid != 0) {
      PacketTraverse<N, K, kAny, kHybrid, false>(nodes, q.bvh.blocks, q.bvh.root, threshold, &p);
    }
    const size_t n = std::min<size_t>(K, q.rays.count - begin);
    for (size_t l = 0; l < n; ++l) {
      const size_t i = begin + l;
      if constexpr (kAny) {
        q.occluded[i] = uint8_t((p.occluded >> l) & 1u);
      } else {
        const bool found = p.prim[l] != kPaddingPrim;
        q.hits.t[i] = found ? p.t[l] : kInf;
        q.hits.u[i] = found ? p.u[l] : 0.0f;
        q.hits.v[i] = found ? p.v[l] : 0.0f;
        q.hits.prim[i] = p.prim[l];
      }
    }
  }
}

/// Every width and query kind of the single-ray kernel, for one dispatch per batch.
inline void SingleKernel(const simd_detail::TraceRequest& q) {
  switch (q.bvh.width) {
    case 4:
      return q.any_hit ? SingleBatch<4, true>(q) : SingleBatch<4, false>(q);
    case 8:
      return q.any_hit ? SingleBatch<8, true>(q) : SingleBatch<8, false>(q);
    default:
      return q.any_hit ? SingleBatch<16, true>(q) : SingleBatch<16, false>(q);
  }
}

/// Every width and query kind of the K-ray packet (or hybrid) kernel.
template <int K, bool kHybrid>
void PacketKernel(const simd_detail::TraceRequest& q) {
  switch (q.bvh.width) {
    case 4:
      return q.any_hit ? PacketBatch<4, K, true, kHybrid>(q) : PacketBatch<4, K, false, kHybrid>(q);
    case 8:
      return q.any_hit ? PacketBatch<8, K, true, kHybrid>(q) : PacketBatch<8, K, false, kHybrid>(q);
    default:
      return q.any_hit ? PacketBatch<16, K, true, kHybrid>(q)
                       : PacketBatch<16, K, false, kHybrid>(q);
  }
}

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_TRAVERSE_INL_H_
