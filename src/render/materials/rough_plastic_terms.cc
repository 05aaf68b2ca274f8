// Mitsuba's roughplastic precomputation: Gauss–Legendre quadrature of the rough interface's
// reflectance and transmittance over the visible-normal sampling map.
#include "render/materials/rough_plastic_terms.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <tuple>
#include <vector>

#include "render/materials/relative_fresnel.h"

namespace lanes {
namespace {

/// An n-point quadrature rule on [−1, 1].
struct QuadratureRule {
  std::vector<double> nodes, weights;
};

/// Gauss–Legendre nodes and weights on [−1, 1] for n points: the roots of the Legendre
/// polynomial P_n by Newton's method from Tricomi's initial guesses, weights 2/((1 − x²)P_n'²)
/// (Abramowitz & Stegun 25.4.29), in double precision.
QuadratureRule GaussLegendre(int n) {
  QuadratureRule rule;
  rule.nodes.assign(size_t(n), 0.0);
  rule.weights.assign(size_t(n), 0.0);
  constexpr double kPiD = 3.14159265358979323846;
  for (int i = 0; i < n; ++i) {
    double x = std::cos(kPiD * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int iter = 0; iter < 100; ++iter) {
      double p0 = 1, p1 = x;  // P_0, P_1, then the three-term recurrence up to P_n
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const double step = p1 / dp;
      x -= step;
      if (std::fabs(step) < 1e-15) break;
    }
    rule.nodes[size_t(i)] = x;
    rule.weights[size_t(i)] = 2 / ((1 - x * x) * dp * dp);
  }
  return rule;
}

/// Mitsuba's rule sizes: 32 points a side when the index seen is above 1, else 128.
const QuadratureRule& RuleFor(float eta) {
  static const QuadratureRule coarse = GaussLegendre(32), fine = GaussLegendre(128);
  return eta > 1 ? coarse : fine;
}

/// ∫ over the visible normals m of wi of G1(wo, m)·(R or T of wi·m), wo reflected or refracted,
/// by the n×n Gauss–Legendre rule on the sampling map's [0, 1]² (Mitsuba's eval_reflectance,
/// eval_transmittance).
double InterfaceIntegral(const MicrofacetDistribution& d, Vec3 wi, float eta, bool transmit) {
  const QuadratureRule& rule = RuleFor(eta);
  const std::vector<double>& nodes = rule.nodes;
  const std::vector<double>& weights = rule.weights;
  const int n = int(nodes.size());
  double sum = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const Vec2 u(float(nodes[size_t(a)] * 0.5 + 0.5), float(nodes[size_t(b)] * 0.5 + 0.5));
      const Vec3 m = d.Sample(wi, u).m;
      const float wi_m = Dot(wi, m);
      const RelativeFresnel fr = FresnelRelative(wi_m, eta);
      Vec3 wo;
      float value;
      if (transmit) {
        wo = m * (wi_m * fr.eta_ti + fr.cos_t) - wi * fr.eta_ti;
        value = wo.z * wi.z >= 0 ? 0.0f : d.G1(wo, m) * (1.0f - fr.r);
      } else {
        wo = m * (2.0f * wi_m) - wi;
        value = wo.z <= 0 || wi.z <= 0 ? 0.0f : d.G1(wo, m) * fr.r;
      }
      sum += double(value) * weights[size_t(a)] * weights[size_t(b)];
    }
  return sum * 0.25;  // the map from [−1, 1]² to [0, 1]²
}

}  // namespace

float RoughPlasticTerms::ExternalTransmittance(float cos_theta) const {
  const float x = cos_theta * float(kResolution - 1);
  const int i = std::clamp(int(x), 0, kResolution - 2);
  const float w = x - float(i);
  return (1.0f - w) * external_transmittance[size_t(i)] + w * external_transmittance[size_t(i + 1)];
}

RoughPlasticTerms ComputeRoughPlasticTerms(MicrofacetType type, float alpha, float eta) {
  const MicrofacetDistribution d(type, alpha, /*sample_visible=*/true);
  RoughPlasticTerms t;
  std::array<double, RoughPlasticTerms::kResolution> internal{};
  // Each cosine is independent; the sum below runs in a fixed order, so the result does not
  // depend on the thread count.
  tbb::parallel_for(0, RoughPlasticTerms::kResolution, [&](int i) {
    const float mu = std::max(1e-6f, float(i) / float(RoughPlasticTerms::kResolution - 1));
    const Vec3 wi(std::sqrt(1.0f - mu * mu), 0.0f, mu);
    t.external_transmittance[size_t(i)] = float(InterfaceIntegral(d, wi, eta, /*transmit=*/true));
    internal[size_t(i)] = InterfaceIntegral(d, wi, 1.0f / eta, /*transmit=*/false) * mu;
  });
  double sum = 0;
  for (double v : internal) sum += v;
  t.internal_reflectance = float(2 * sum / RoughPlasticTerms::kResolution);
  return t;
}

void PrepareRoughPlastic(Bsdf* b) {
  // Scenes repeat a material across many shapes; the terms depend on three numbers only, so
  // they are computed once per distinct triple.
  using Key = std::tuple<MicrofacetType, float, float>;
  static std::mutex mutex;
  static std::map<Key, std::shared_ptr<const RoughPlasticTerms>> cache;
  const Key key(b->distribution, b->alpha_u.value.x, b->int_ior / b->ext_ior);
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto found = cache.find(key);
    if (found != cache.end()) {
      b->rough_plastic = found->second;
      return;
    }
  }
  auto terms = std::make_shared<const RoughPlasticTerms>(
      ComputeRoughPlasticTerms(std::get<0>(key), std::get<1>(key), std::get<2>(key)));
  std::lock_guard<std::mutex> lock(mutex);
  b->rough_plastic = cache.emplace(key, std::move(terms)).first->second;
}

}  // namespace lanes
