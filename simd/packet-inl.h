// Per-target ray packet: K rays set up for the packet tests in structure-of-arrays form,
// with the frustum that bounds them.

#if defined(LANES_SIMD_PACKET_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef LANES_SIMD_PACKET_INL_H_
#undef LANES_SIMD_PACKET_INL_H_
#else
#define LANES_SIMD_PACKET_INL_H_
#endif

#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "simd/traverse_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace lanes {
namespace HWY_NAMESPACE {
namespace traverse {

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

  /// Brings frustum_tfar down to the largest best t of a valid ray, once closest hits have
  /// been found, so that the frustum culls what no ray can reach any more.
  void ShrinkFrustum() {
    float far = -kInf;
    for (uint32_t bits = valid; bits != 0; bits &= bits - 1) far = std::max(far, t[__builtin_ctz(bits)]);
    frustum_tfar = far;
  }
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
    // Invalid lanes get harmless stand-ins (1 for reciprocals, else 0): NaN t keeps them
    // out of every test.
    const V values[] = {ox,    oy,  oz,  one / dx,  one / dy,  one / dz, tnear,
                        okx,   oky, okz, dkx / dkz, dky / dkz, one / dkz};
    float* const rows[] = {p->ox, p->oy, p->oz, p->ix, p->iy, p->iz, p->tnear,
                           p->px, p->py, p->pz, p->sx, p->sy, p->sz};
    constexpr uint32_t kReciprocalRows = 1u << 3 | 1u << 4 | 1u << 5 | 1u << 12;
    for (size_t k = 0; k < std::size(rows); ++k) {
      const V stand_in = (kReciprocalRows >> k & 1u) != 0 ? one : zero;
      hn::Store(hn::IfThenElse(valid, values[k], stand_in), d, rows[k] + c);
    }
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
  // The frustum: extremes over the valid lanes of the origins (0-2), the reciprocals (3-5),
  // tnear (6) and the best t (7).
  const float* quantities[8] = {p->ox, p->oy, p->oz, p->ix, p->iy, p->iz, p->tnear, p->t};
  float lo[8], hi[8];
  for (int q = 0; q < 8; ++q) {
    lo[q] = kInf;
    hi[q] = -kInf;
  }
  for (size_t c = 0; c < size_t(K); c += lanes) {
    const auto valid = hn::RebindMask(
        d, hn::Ne(hn::And(hn::Set(du, p->valid >> c), hn::Set(du, 1u) << hn::Iota(du, 0)),
                  hn::Zero(du)));
#pragma GCC unroll 8
    for (int q = 0; q < 8; ++q) {
      const V x = hn::Load(d, quantities[q] + c);
      lo[q] = std::min(lo[q], hn::GetLane(hn::MinOfLanes(d, hn::IfThenElse(valid, x, inf))));
      hi[q] = std::max(hi[q], hn::GetLane(hn::MaxOfLanes(d, hn::IfThenElse(valid, x, hn::Neg(inf)))));
    }
  }
  const float* org_lo = lo;
  const float* org_hi = hi;
  const float* inv_lo = lo + 3;
  const float* inv_hi = hi + 3;
  const float tnear_lo = lo[6], tfar_hi = hi[7];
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

}  // namespace traverse
}  // namespace HWY_NAMESPACE
}  // namespace lanes
HWY_AFTER_NAMESPACE();

#endif  // LANES_SIMD_PACKET_INL_H_
