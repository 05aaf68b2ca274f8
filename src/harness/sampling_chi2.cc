#include "harness/sampling_chi2.h"

#include <tbb/parallel_for.h>

#include <cmath>

#include "core/error.h"
#include "core/rng.h"
#include "core/warp.h"
#include "render/materials/fresnel.h"

namespace lanes {
namespace {

constexpr uint64_t kChunk = 1 << 16;  // samples per parallel task
constexpr double kTwoPi = 6.283185307179586476925;

/// Fills the empty `table` with the samples of `sample(u, &x, &y)` (false: rejected), in
/// parallel chunks whose tables merge in chunk order.
template <typename Sampler>
void FillTable(const Sampler& sample, uint64_t count, const SamplingChi2Options& options, Chi2Table* table) {
  for (double o : table->observed()) LANES_CHECK(o == 0);  // the chunk tables start as copies
  const uint64_t chunks = (count + kChunk - 1) / kChunk;
  std::vector<Chi2Table> parts(chunks, *table);
  tbb::parallel_for(uint64_t(0), chunks, [&](uint64_t c) {
    Chi2Table& part = parts[c];
    const uint64_t end = std::min(count, (c + 1) * kChunk);
    for (uint64_t k = c * kChunk; k < end; ++k) {
      Pcg32 rng = SampleRng(options.seed, options.stream, k);
      const float u0 = rng.NextFloat();
      const Vec2 u(u0, rng.NextFloat());
      double x = 0, y = 0;
      if (sample(u, &x, &y)) part.Add(x, y);
    }
  });
  for (const Chi2Table& part : parts) table->Merge(part);
}

/// The (cos θ, φ) table of a directional sampler against a solid-angle density.
template <typename Sampler, typename Density>
Chi2Result TestDirections(const Sampler& sample_direction, const Density& pdf, const SamplingChi2Options& options) {
  const int res = options.resolution;
  Chi2Table table(res, 2 * res, -1.0, 1.0, 0.0, kTwoPi);
  const uint64_t n = SamplingChi2SampleCount(options, table.cell_count());
  FillTable(
      [&](Vec2 u, double* x, double* y) {
        Vec3 w;
        if (!sample_direction(u, &w)) return false;
        const Vec2 c = DirectionToCosThetaPhi(w);
        *x = c.x;
        *y = c.y;
        return true;
      },
      n, options, &table);
  table.IntegrateExpected([&](double cos_theta, double phi) { return double(pdf(CosThetaPhiToDirection(cos_theta, phi))); },
                          double(n));
  return table.Test(double(n), options.min_expected, options.level);
}

/// Snell refraction of wi through the z = 0 interface (ext_ior above, int_ior below), for the
/// delta test; computed with the vector form, independently of the BSDF's own code path.
bool IdealRefraction(Vec3 wi, float ext_ior, float int_ior, Vec3* wt) {
  const Vec3 n = wi.z > 0 ? Vec3(0, 0, 1) : Vec3(0, 0, -1);
  const float eta = wi.z > 0 ? ext_ior / int_ior : int_ior / ext_ior;
  const float c = Dot(wi, n);
  const float k = 1 - eta * eta * (1 - c * c);
  if (k < 0) return false;
  *wt = -wi * eta + n * (eta * c - std::sqrt(k));
  return true;
}

Chi2Result TestDeltaBsdf(const Bsdf& bsdf, Vec3 wi, const SamplingChi2Options& options) {
  // As many samples as a 10×20 table would get: enough to see a Fresnel split off by 1%.
  const uint64_t n = SamplingChi2SampleCount(options, 200);
  const Vec3 reflected(-wi.x, -wi.y, wi.z);
  Vec3 refracted;
  const bool can_refract = bsdf.type == BsdfType::kDielectric && IdealRefraction(wi, bsdf.ext_ior, bsdf.int_ior, &refracted);
  double p_reflect = 0, p_refract = 0;
  if (bsdf.type == BsdfType::kMirror || bsdf.type == BsdfType::kConductor) {
    p_reflect = wi.z > 0 ? 1.0 : 0.0;
  } else {
    p_reflect = FresnelDielectric(wi.z, bsdf.ext_ior, bsdf.int_ior);
    p_refract = can_refract ? 1.0 - p_reflect : 0.0;
  }
  // Cells: 0 reflected, 1 refracted; x is the outcome, the table's second axis is unused.
  Chi2Table table(2, 1, 0.0, 2.0, 0.0, 1.0);
  FillTable(
      [&](Vec2 u, double* x, double* y) {
        BsdfSample s;
        if (!bsdf.Sample(wi, u, Vec2(), &s)) return false;
        *y = 0.5;
        constexpr float kTolerance = 1e-4f;
        if (s.delta && Length(s.wo - reflected) < kTolerance) {
          *x = 0.5;
        } else if (s.delta && can_refract && Length(s.wo - refracted) < kTolerance) {
          *x = 1.5;
        } else {
          *x = -1;  // neither ideal direction: outside the table, so stray
        }
        return true;
      },
      n, options, &table);
  table.mutable_expected() = {p_reflect * double(n), p_refract * double(n)};
  return table.Test(double(n), options.min_expected, options.level);
}

Vec3 IncidentDirection(float theta_deg) {
  const float t = theta_deg * kPi / 180.0f;
  return {std::sin(t), 0.0f, std::cos(t)};
}

Bsdf WarpBsdf(const WarpParams& p) {
  Bsdf b;
  b.type = BsdfType::kMicrofacet;
  b.alpha = p.alpha;
  b.kd = Vec3(p.kd);
  return b;
}

/// One warp sample as a direction (planar warps put the point in x, y).
bool WarpSample(WarpKind kind, const WarpParams& p, Vec2 u, Vec3* out) {
  switch (kind) {
    case WarpKind::kSquare: {
      const Vec2 q = SquareToUniformSquare(u);
      *out = Vec3(q.x, q.y, 0);
      return true;
    }
    case WarpKind::kTent: {
      const Vec2 q = SquareToTent(u);
      *out = Vec3(q.x, q.y, 0);
      return true;
    }
    case WarpKind::kDisk: {
      const Vec2 q = SquareToUniformDisk(u);
      *out = Vec3(q.x, q.y, 0);
      return true;
    }
    case WarpKind::kUniformSphere:
      *out = SquareToUniformSphere(u);
      return true;
    case WarpKind::kUniformHemisphere:
      *out = SquareToUniformHemisphere(u);
      return true;
    case WarpKind::kCosineHemisphere:
      *out = SquareToCosineHemisphere(u);
      return true;
    case WarpKind::kBeckmann:
      *out = SquareToBeckmann(u, p.alpha);
      return true;
    case WarpKind::kGgxVisibleNormal:
      *out = SquareToGgxVisibleNormal(u, IncidentDirection(p.theta_deg), p.alpha);
      return true;
    case WarpKind::kMicrofacetBrdf: {
      BsdfSample s;
      if (!WarpBsdf(p).Sample(IncidentDirection(p.theta_deg), u, Vec2(), &s)) return false;
      *out = s.wo;
      return true;
    }
  }
  return false;
}

double WarpDensity(WarpKind kind, const WarpParams& p, Vec3 v) {
  switch (kind) {
    case WarpKind::kSquare:
      return UniformSquarePdf(Vec2(v.x, v.y));
    case WarpKind::kTent:
      return TentPdf(Vec2(v.x, v.y));
    case WarpKind::kDisk:
      return UniformDiskPdf(Vec2(v.x, v.y));
    case WarpKind::kUniformSphere:
      return UniformSpherePdf(v);
    case WarpKind::kUniformHemisphere:
      return UniformHemispherePdf(v);
    case WarpKind::kCosineHemisphere:
      return CosineHemispherePdf(v);
    case WarpKind::kBeckmann:
      return BeckmannPdf(v, p.alpha);
    case WarpKind::kGgxVisibleNormal:
      return GgxVisibleNormalPdf(IncidentDirection(p.theta_deg), v, p.alpha);
    case WarpKind::kMicrofacetBrdf:
      return WarpBsdf(p).Pdf(IncidentDirection(p.theta_deg), v);
  }
  return 0;
}

struct WarpName {
  WarpKind kind;
  const char* name;
};
constexpr WarpName kWarpNames[] = {
    {WarpKind::kSquare, "square"},
    {WarpKind::kTent, "tent"},
    {WarpKind::kDisk, "disk"},
    {WarpKind::kUniformSphere, "uniform_sphere"},
    {WarpKind::kUniformHemisphere, "uniform_hemisphere"},
    {WarpKind::kCosineHemisphere, "cosine_hemisphere"},
    {WarpKind::kBeckmann, "beckmann"},
    {WarpKind::kGgxVisibleNormal, "ggx_vndf"},
    {WarpKind::kMicrofacetBrdf, "microfacet_brdf"},
};

}  // namespace

uint64_t SamplingChi2SampleCount(const SamplingChi2Options& options, int cells) {
  return options.sample_count > 0 ? options.sample_count : uint64_t(cells) * 5000;
}

Chi2Result Chi2TestBsdf(const Bsdf& bsdf, Vec3 wi, const SamplingChi2Options& options) {
  if (bsdf.IsDelta()) return TestDeltaBsdf(bsdf, wi, options);
  return TestDirections(
      [&](Vec2 u, Vec3* w) {
        BsdfSample s;
        if (!bsdf.Sample(wi, u, Vec2(), &s)) return false;
        *w = s.wo;
        return true;
      },
      [&](Vec3 wo) { return bsdf.Pdf(wi, wo); }, options);
}

bool ParseWarpKind(const std::string& name, WarpKind* kind) {
  for (const WarpName& w : kWarpNames)
    if (name == w.name) {
      *kind = w.kind;
      return true;
    }
  return false;
}

const char* WarpKindName(WarpKind kind) {
  for (const WarpName& w : kWarpNames)
    if (w.kind == kind) return w.name;
  return "?";
}

std::vector<std::string> WarpKindNames() {
  std::vector<std::string> names;
  for (const WarpName& w : kWarpNames) names.push_back(w.name);
  return names;
}

bool IsPlanarWarp(WarpKind kind) {
  return kind == WarpKind::kSquare || kind == WarpKind::kTent || kind == WarpKind::kDisk;
}

Chi2Result Chi2TestWarp(WarpKind sampler, WarpKind density, const WarpParams& params,
                        const SamplingChi2Options& options) {
  LANES_CHECK(IsPlanarWarp(sampler) == IsPlanarWarp(density));
  if (!IsPlanarWarp(sampler))
    return TestDirections([&](Vec2 u, Vec3* w) { return WarpSample(sampler, params, u, w); },
                          [&](Vec3 w) { return WarpDensity(density, params, w); }, options);
  const double lo = sampler == WarpKind::kSquare ? 0.0 : -1.0;
  const int res = 2 * options.resolution;
  Chi2Table table(res, res, lo, 1.0, lo, 1.0);
  const uint64_t n = SamplingChi2SampleCount(options, table.cell_count());
  FillTable(
      [&](Vec2 u, double* x, double* y) {
        Vec3 p;
        if (!WarpSample(sampler, params, u, &p)) return false;
        *x = p.x;
        *y = p.y;
        return true;
      },
      n, options, &table);
  table.IntegrateExpected([&](double x, double y) { return WarpDensity(density, params, Vec3(float(x), float(y), 0)); },
                          double(n));
  return table.Test(double(n), options.min_expected, options.level);
}

}  // namespace lanes
