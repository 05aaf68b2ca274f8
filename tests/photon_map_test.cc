// The photon map's lookups against brute force over every photon, the vectorised range scans
// on every SIMD target against a scalar loop, and the density estimate against the sum of
// Eval over the photons within the radius.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/frame.h"
#include "core/rng.h"
#include "core/warp.h"
#include "render/integrators/photon_density.h"
#include "render/integrators/photon_map.h"
#include "simd/photon_gather.h"
#include "simd_target_param.h"

namespace lanes {
namespace {

float Distance2(Vec3 a, Vec3 b) {
  const float dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return dx * dx + dy * dy + dz * dz;
}

/// Photons in three layouts: spread through a box, on one plane, and in one tight cluster far
/// from the origin (which stresses the cells' rounding).
std::vector<Photon> MakePhotons(int layout, size_t count, uint64_t seed) {
  Pcg32 rng(seed, 11);
  std::vector<Photon> out(count);
  for (Photon& ph : out) {
    const float a = rng.NextFloat(), b = rng.NextFloat(), c = rng.NextFloat();
    if (layout == 0) ph.p = Vec3(a * 4 - 2, b * 3, c * 2 - 5);
    if (layout == 1) ph.p = Vec3(a * 4, 1.5f, b * 4);
    if (layout == 2) ph.p = Vec3(1000.0f + a * 0.01f, -2000.0f + b * 0.01f, 500.0f + c * 0.01f);
    ph.wi = SquareToUniformSphere(Vec2(rng.NextFloat(), rng.NextFloat()));
    ph.power = Vec3(rng.NextFloat(), rng.NextFloat(), rng.NextFloat());
  }
  return out;
}

/// Sorted (position.x, position.y, position.z) of the photons within r of q, for comparing sets.
std::vector<std::array<float, 3>> NearBrute(const std::vector<Photon>& photons, Vec3 q, float r) {
  std::vector<std::array<float, 3>> out;
  for (const Photon& ph : photons)
    if (Distance2(ph.p, q) <= r * r) out.push_back({ph.p.x, ph.p.y, ph.p.z});
  std::sort(out.begin(), out.end());
  return out;
}

TEST(PhotonMap, VisitsExactlyThePhotonsWithinTheRadiusOnce) {
  for (int layout = 0; layout < 3; ++layout) {
    const std::vector<Photon> photons = MakePhotons(layout, 3000, 5 + layout);
    for (float r : {0.001f, 0.05f, 0.3f, 10.0f}) {
      for (int cells : {1, 2, 3}) {
        const PhotonMap map(photons, r, cells);
        Pcg32 rng(1, 2);
        for (int t = 0; t < 60; ++t) {
          // Half the queries at a photon (a dense neighbourhood), half anywhere near the set.
          Vec3 q = photons[(rng.NextU32() % (uint32_t(photons.size())))].p;
          if (t % 2) q = q + Vec3(rng.NextFloat() - 0.5f, rng.NextFloat() - 0.5f, rng.NextFloat() - 0.5f) * (4 * r);
          std::vector<std::array<float, 3>> got;
          map.ForEachNear(q, [&](const Photon& ph) { got.push_back({ph.p.x, ph.p.y, ph.p.z}); });
          std::sort(got.begin(), got.end());
          ASSERT_EQ(got, NearBrute(photons, q, r)) << "layout " << layout << " r " << r << " cells " << cells;
          // Runs never overlap: each photon is in at most one.
          std::vector<int> seen(photons.size(), 0);
          map.ForEachRunNear(q, [&](uint32_t b, uint32_t e) {
            for (uint32_t i = b; i < e; ++i) ASSERT_EQ(seen[i]++, 0);
          });
        }
      }
    }
  }
  const PhotonMap empty({}, 1.0f);
  int visits = 0;
  empty.ForEachNear(Vec3(0.0f), [&](const Photon&) { ++visits; });
  EXPECT_EQ(visits, 0);
}

class PhotonScanTest : public testing::SimdTargetTest {};

TEST_P(PhotonScanTest, RangeScansMatchAScalarLoop) {
  const std::vector<Photon> photons = MakePhotons(0, 517, 9);
  const PhotonMap map(photons, 0.5f);
  const PhotonArrays& a = map.arrays();
  Pcg32 rng(3, 4);
  std::vector<uint32_t> out(map.size());
  for (int t = 0; t < 200; ++t) {
    const uint32_t begin = (rng.NextU32() % (uint32_t(map.size())));
    const uint32_t end = std::min<uint32_t>(uint32_t(map.size()), begin + (rng.NextU32() % (80)));
    const Vec3 q = map.Get(begin).p + Vec3(0.1f, -0.2f, 0.05f);
    const Vec3 n = SquareToUniformSphere(Vec2(rng.NextFloat(), rng.NextFloat()));
    const float r2 = 0.25f;
    std::vector<uint32_t> want;
    Vec3 above(0.0f), below(0.0f);
    for (uint32_t i = begin; i < end; ++i) {
      const Photon ph = map.Get(i);
      const Vec3 d = ph.p - q;
      if ((d.x * d.x + d.y * d.y) + d.z * d.z > r2) continue;
      want.push_back(i);
      const float c = (ph.wi.x * n.x + ph.wi.y * n.y) + ph.wi.z * n.z;
      if (c > 0) above = above + ph.power;
      if (c < 0) below = below + ph.power;
    }
    const size_t got = SelectNearPhotons(a, begin, end, q, r2, out.data());
    ASSERT_EQ(std::vector<uint32_t>(out.begin(), out.begin() + long(got)), want) << begin << ".." << end;
    PhotonPowerSums sums;
    SumPhotonPower(a, begin, end, q, n, r2, &sums);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(sums.above[c], above[c], 1e-5f * (1 + above[c]));
      EXPECT_NEAR(sums.below[c], below[c], 1e-5f * (1 + below[c]));
    }
  }
}

LANES_INSTANTIATE_PER_SIMD_TARGET(PhotonScanTest);

TEST(PhotonDensity, EqualsTheSumOfEvalOverThePhotonsWithinTheRadius) {
  const std::vector<Photon> photons = MakePhotons(1, 4000, 21);
  const float radius = 0.4f;
  const PhotonMap map(photons, radius);
  std::vector<Bsdf> bsdfs(3);
  bsdfs[0].albedo = Vec3(0.8f, 0.5f, 0.2f);
  bsdfs[1] = bsdfs[0];
  bsdfs[1].two_sided = true;
  bsdfs[2].type = BsdfType::kRoughConductor;
  bsdfs[2].alpha = 0.3f;
  PhotonGatherScratch scratch;
  Pcg32 rng(8, 1);
  for (const Bsdf& bsdf : bsdfs) {
    for (int t = 0; t < 40; ++t) {
      SurfacePoint sp;
      sp.p = Vec3(rng.NextFloat() * 4, 1.5f, rng.NextFloat() * 4);
      sp.ns = sp.ng = t % 2 ? Vec3(0, 1, 0) : Vec3(0, -1, 0);
      const Frame frame(sp.ns);
      const Vec3 wi = Normalize(Vec3(0.3f, t % 4 < 2 ? 0.8f : -0.8f, 0.1f));
      Vec3 want(0.0f);
      for (const Photon& ph : photons)
        if (Distance2(ph.p, sp.p) <= radius * radius) want = want + bsdf.Eval(wi, frame.ToLocal(ph.wi), sp.TextureAt()) * ph.power;
      const Vec3 got = GatherPhotons(map, bsdf, frame, wi, sp, scratch);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-4f * (1 + want[c])) << BsdfTypeName(bsdf.type);
    }
  }
}

}  // namespace
}  // namespace lanes
