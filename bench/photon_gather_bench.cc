// The photon mapper's density estimate on its own: 5M photons on the six walls of a
// Cornell-sized box (5.5 m), radius 0.1 m (about a thousand photons a lookup, as in
// scenes/cornell/cornell_pmap.xml), looked up at photon positions by the routes
// GatherPhotons takes (vectorised sums by side for a Lambertian BSDF, EvalBatch otherwise) and
// by the per-photon Eval loop the estimate is defined by, for grid cells of 1, 2 and 3 per
// radius. Each benchmark first checks its estimate against the per-photon loop.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/frame.h"
#include "core/rng.h"
#include "core/warp.h"
#include "render/integrators/photon_density.h"
#include "render/integrators/photon_map.h"

namespace lanes::bench {
namespace {

constexpr size_t kPhotons = 5000000;
constexpr float kRadius = 0.1f, kBox = 5.5f;
constexpr int kQueries = 1024;

struct GatherInput {
  std::vector<Photon> photons;
  std::vector<SurfacePoint> queries;
};

/// A point on wall `w` of the box at (a, b) in [0, 1)², with the wall's inward normal.
SurfacePoint OnWall(int w, float a, float b) {
  SurfacePoint sp;
  const float s = a * kBox, t = b * kBox, far = kBox;
  switch (w) {
    case 0: sp.p = Vec3(s, 0, t), sp.ns = Vec3(0, 1, 0); break;
    case 1: sp.p = Vec3(s, far, t), sp.ns = Vec3(0, -1, 0); break;
    case 2: sp.p = Vec3(0, s, t), sp.ns = Vec3(1, 0, 0); break;
    case 3: sp.p = Vec3(far, s, t), sp.ns = Vec3(-1, 0, 0); break;
    case 4: sp.p = Vec3(s, t, 0), sp.ns = Vec3(0, 0, 1); break;
    default: sp.p = Vec3(s, t, far), sp.ns = Vec3(0, 0, -1); break;
  }
  sp.ng = sp.ns;
  return sp;
}

const GatherInput& Input() {
  static const GatherInput input = [] {
    GatherInput in;
    Pcg32 rng(3, 9);
    in.photons.resize(kPhotons);
    for (Photon& ph : in.photons) {
      const SurfacePoint sp = OnWall(int(rng.NextU32() % 6), rng.NextFloat(), rng.NextFloat());
      const Frame frame(sp.ns);
      ph.p = sp.p;
      ph.wi = frame.ToWorld(SquareToCosineHemisphere(Vec2(rng.NextFloat(), rng.NextFloat())));
      ph.power = Vec3(1e-6f * rng.NextFloat(), 1e-6f, 1e-6f);
    }
    for (int q = 0; q < kQueries; ++q) in.queries.push_back(OnWall(q % 6, rng.NextFloat(), rng.NextFloat()));
    return in;
  }();
  return input;
}

const PhotonMap& Map(int cells) {
  static std::unique_ptr<PhotonMap> maps[4];
  if (!maps[cells]) maps[cells] = std::make_unique<PhotonMap>(Input().photons, kRadius, cells);
  return *maps[cells];
}

Bsdf MakeBsdf(bool lambertian) {
  Bsdf b;
  b.albedo = Vec3(0.7f);
  if (!lambertian) {
    b.type = BsdfType::kRoughConductor;
    b.alpha = 0.3f;
  }
  return b;
}

Vec3 PerPhotonEval(const PhotonMap& map, const Bsdf& bsdf, const SurfacePoint& sp) {
  const Frame frame(sp.ns);
  const Vec3 wi = Normalize(Vec3(0.2f, 0.3f, 0.9f));
  Vec3 sum(0.0f);
  map.ForEachNear(sp.p, [&](const Photon& ph) { sum = sum + bsdf.Eval(wi, frame.ToLocal(ph.wi), sp.TextureAt()) * ph.power; });
  return sum;
}

void PhotonGather(benchmark::State& state, bool lambertian, bool per_photon) {
  const int cells = int(state.range(0));
  const PhotonMap& map = Map(cells);
  const Bsdf bsdf = MakeBsdf(lambertian);
  const Vec3 wi = Normalize(Vec3(0.2f, 0.3f, 0.9f));
  PhotonGatherScratch scratch;
  auto estimate = [&](const SurfacePoint& sp) {
    return per_photon ? PerPhotonEval(map, bsdf, sp) : GatherPhotons(map, bsdf, Frame(sp.ns), wi, sp, scratch);
  };
  for (int q = 0; q < 16; ++q) {
    const Vec3 want = PerPhotonEval(map, bsdf, Input().queries[q]), got = estimate(Input().queries[q]);
    if (std::fabs(got.x - want.x) > 1e-4f * (std::fabs(want.x) + 1e-9f)) throw std::runtime_error("photon gather disagrees");
  }
  double sink = 0;
  for (auto _ : state)
    for (const SurfacePoint& sp : Input().queries) sink += estimate(sp).x;
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(int64_t(state.iterations()) * kQueries);
}

void Lambertian(benchmark::State& s) { PhotonGather(s, true, false); }
void LambertianPerPhoton(benchmark::State& s) { PhotonGather(s, true, true); }
void Glossy(benchmark::State& s) { PhotonGather(s, false, false); }
void GlossyPerPhoton(benchmark::State& s) { PhotonGather(s, false, true); }

BENCHMARK(Lambertian)->Name("PhotonGather/lambertian/vectorised")->ArgName("cells_per_radius")->DenseRange(1, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(LambertianPerPhoton)->Name("PhotonGather/lambertian/per_photon_eval")->ArgName("cells_per_radius")->DenseRange(1, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(Glossy)->Name("PhotonGather/roughconductor/batched_eval")->ArgName("cells_per_radius")->DenseRange(1, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(GlossyPerPhoton)->Name("PhotonGather/roughconductor/per_photon_eval")->ArgName("cells_per_radius")->DenseRange(1, 3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lanes::bench
