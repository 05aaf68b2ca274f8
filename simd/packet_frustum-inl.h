// Per-target frustum tests of a packet: which children of a node, and which triangles of a
// leaf, any of its rays may reach (interval arithmetic over the packet's rays).

#if defined(LANES_SIMD_PACKET_FRUSTUM_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef LANES_SIMD_PACKET_FRUSTUM_INL_H_
#undef LANES_SIMD_PACKET_FRUSTUM_INL_H_
#else
#define LANES_SIMD_PACKET_FRUSTUM_INL_H_
#endif

#include <hwy/highway.h>

#include "simd/packet-inl.h"
#include "simd/single_leaf-inl.h"
#include "simd/traverse_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace traverse {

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

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_PACKET_FRUSTUM_INL_H_
