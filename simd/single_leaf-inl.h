// Per-target leaf test of one ray: a leaf's triangles in the lanes, for the single-ray walk
// and for the packet walk's rays that reach a leaf nearly alone.

#if defined(LANES_SIMD_SINGLE_LEAF_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef LANES_SIMD_SINGLE_LEAF_INL_H_
#undef LANES_SIMD_SINGLE_LEAF_INL_H_
#else
#define LANES_SIMD_SINGLE_LEAF_INL_H_
#endif

#include <hwy/highway.h>

#include "simd/traverse_common-inl.h"
#include "simd/triangle_test-inl.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace traverse {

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

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_SINGLE_LEAF_INL_H_
