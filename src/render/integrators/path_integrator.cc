// The wavefront engine behind Nori's direct and path integrators. Per bounce, for the whole
// batch of live paths: one closest-hit trace, SoA shading (emission found, an emitter sample,
// a BSDF sample for the next segment), one any-hit trace of the emitter samples' shadow rays,
// then compaction of the paths that continue.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/frame.h"
#include "render/integrators/integrator.h"
#include "render/integrators/path_strategy.h"
#include "render/assembly/scene.h"
#include "render/integrators/shadow_batch.h"

namespace lanes {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

/// The power heuristic with β = 2 (Veach 1997, eq. 9.13) for a sample of density a
/// competing with a strategy of density b.
float PowerHeuristic(float a, float b) {
  const float a2 = a * a, b2 = b * b;
  return a2 > 0 ? a2 / (a2 + b2) : 0.0f;
}

class PathIntegrator final : public Integrator {
 public:
  explicit PathIntegrator(PathStrategy strategy) : s_(std::move(strategy)) {}
  const char* name() const override { return s_.name.c_str(); }

  uint64_t Li(const Scene& scene, const RayBatch& camera_rays, std::span<Pcg32> rngs, TraceScratch& scratch,
              std::span<Vec3> radiance) const override {
    const size_t n = camera_rays.size();
    std::fill(radiance.begin(), radiance.end(), Vec3(0.0f));
    PathState& paths = scratch.paths;
    paths.Resize(n);
    paths.rays = camera_rays;  // after Resize, which would drop the batch's coherent-run promise
    for (size_t i = 0; i < n; ++i) {
      paths.throughput[i] = Vec3(1.0f);
      paths.owner[i] = uint32_t(i);
      paths.prev_pdf[i] = 0.0f;
      paths.prev_delta[i] = 1;  // the camera ray: emission it finds is never double counted
      paths.eta_scale[i] = 1.0f;
    }
    uint64_t traced = 0;
    for (int depth = 0; paths.size() > 0; ++depth) {
      traced += Bounce(scene, depth, rngs, scratch, radiance);
      std::swap(scratch.paths, scratch.next_paths);
    }
    return traced;
  }

 private:
  /// Weight of emission reached by a ray of the given origin (emitter density light_pdf).
  float EmissionWeight(bool prev_delta, float prev_pdf, float light_pdf) const {
    switch (s_.emission) {
      case EmissionWeighting::kAlways: return 1.0f;
      case EmissionWeighting::kAfterDeltaOnly: return prev_delta ? 1.0f : 0.0f;
      case EmissionWeighting::kMis: return prev_delta ? 1.0f : PowerHeuristic(prev_pdf, light_pdf);
    }
    return 0.0f;
  }

  bool Allows(int segments) const { return s_.max_depth < 0 || segments <= s_.max_depth; }

  /// Traces the live paths' current segment (the depth-th, from 0), shades, and writes the
  /// paths that continue to scratch.next_paths. Returns the rays traced.
  uint64_t Bounce(const Scene& scene, int depth, std::span<Pcg32> rngs, TraceScratch& scratch,
                  std::span<Vec3> radiance) const {
    const PathState& cur = scratch.paths;
    PathState& next = scratch.next_paths;
    const size_t live = cur.size();
    scene.accel->Intersect(cur.rays, &scratch.hits);
    next.Resize(live);
    BeginShadowBatch(scratch, live);
    scratch.shadow_value.resize(live);
    const LightSet& lights = scene.lights;
    const bool sample_emitters = s_.emitter_sampling && !lights.empty() && Allows(depth + 2);
    const bool continue_paths = s_.bsdf_continuation && Allows(depth + 2);
    size_t shadow_count = 0, next_count = 0;

    for (size_t k = 0; k < live; ++k) {
      const uint32_t owner = cur.owner[k];
      const Vec3 throughput = cur.throughput[k];
      const Vec3 origin(cur.rays.ox[k], cur.rays.oy[k], cur.rays.oz[k]);
      const Vec3 dir(cur.rays.dx[k], cur.rays.dy[k], cur.rays.dz[k]);
      const bool prev_delta = cur.prev_delta[k] != 0;
      Vec3 gathered(0.0f);
      if (scratch.hits.prim[k] == kInvalidPrim) {
        if (lights.HasEnvironment()) {
          const Vec3 le = lights.Background(dir);
          if (!IsBlack(le))
            gathered = le * EmissionWeight(prev_delta, cur.prev_pdf[k], lights.BackgroundPdf(dir));
        }
        Accumulate(radiance[owner], throughput * gathered);
        continue;
      }
      const SurfacePoint sp = scene.Surface(scratch.hits.prim[k], scratch.hits.u[k], scratch.hits.v[k]);
      if (lights.IsEmissive(sp.mesh)) {
        const Vec3 le = lights.AreaRadiance(sp.mesh, sp.ns, -dir);
        if (!IsBlack(le))
          gathered = le * EmissionWeight(prev_delta, cur.prev_pdf[k], lights.AreaPdf(sp.mesh, origin, sp.p, sp.ns));
        Accumulate(radiance[owner], throughput * gathered);
      }
      const Bsdf& bsdf = scene.bsdfs[sp.mesh];
      const bool delta = bsdf.IsDelta();
      const Frame frame(sp.ns);
      const Vec3 wi = frame.ToLocal(-dir);
      Pcg32& rng = rngs[owner];

      if (sample_emitters && !delta) {
        const float u_select = rng.NextFloat();
        const Vec2 u(rng.NextFloat(), rng.NextFloat());
        const LightSample ls = lights.Sample(sp.p, u_select, u);
        if (!IsBlack(ls.value)) {
          const Vec3 wo = frame.ToLocal(ls.wi);
          Vec3 c = throughput * bsdf.Eval(wi, wo, sp.uv) * (std::fabs(wo.z) * ls.value);
          if (s_.emission == EmissionWeighting::kMis && !ls.delta) c = c * PowerHeuristic(ls.pdf, bsdf.Pdf(wi, wo));
          if (!IsBlack(c) && IsFinite(c)) {
            const Vec3 shadow_origin = OffsetRayOrigin(sp, ls.wi, scene.scale());
            Ray shadow{shadow_origin, ls.wi, 0.0f, kInfinity};
            if (std::isfinite(ls.distance)) {
              // Aim from the offset origin at the light point itself and stop just short of
              // it: along wi from the moved origin the ray would meet the light early.
              const Vec3 to_light = sp.p + ls.wi * ls.distance - shadow_origin;
              const float length = Length(to_light);
              shadow.direction = to_light / length;
              shadow.tfar = length * (1.0f - 1e-4f);
            }
            scratch.shadow_rays.Set(shadow_count, shadow);
            scratch.shadow_owner[shadow_count] = owner;
            scratch.shadow_value[shadow_count++] = c;
          }
        }
      }

      if (!continue_paths || (s_.delta_continuation_only && !delta)) continue;
      BsdfSample bs;
      if (!bsdf.Sample(wi, Vec2(rng.NextFloat(), rng.NextFloat()), sp.uv, &bs)) continue;
      Vec3 next_throughput = throughput * bs.weight;
      if (IsBlack(next_throughput) || !IsFinite(next_throughput)) continue;
      const float eta_scale = cur.eta_scale[k] * bs.eta;
      if (depth + 1 >= s_.roulette_depth) {
        // Survive with probability ∝ throughput, undoing the radiance scaling of refraction
        // so paths inside glass are not killed for a factor that cancels on the way out.
        const float survive = std::min(MaxComponent(next_throughput) * eta_scale * eta_scale, 0.99f);
        if (!(rng.NextFloat() < survive)) continue;
        next_throughput = next_throughput / survive;
      }
      const Vec3 wo_world = frame.ToWorld(bs.wo);
      next.rays.Set(next_count, Ray{OffsetRayOrigin(sp, wo_world, scene.scale()), wo_world, 0.0f, kInfinity});
      next.throughput[next_count] = next_throughput;
      next.owner[next_count] = owner;
      next.prev_pdf[next_count] = bs.pdf;
      next.prev_delta[next_count] = bs.delta ? 1 : 0;
      next.eta_scale[next_count] = eta_scale;
      ++next_count;
    }

    TraceShadowBatch(scene, scratch, shadow_count);
    for (size_t j = 0; j < shadow_count; ++j)
      if (!scratch.occluded[j]) Accumulate(radiance[scratch.shadow_owner[j]], scratch.shadow_value[j]);
    next.Resize(next_count);
    return live + shadow_count;
  }

  /// Adds a contribution, dropping a non-finite one (a degenerate sample must not poison the pixel).
  static void Accumulate(Vec3& sum, Vec3 c) {
    if (IsFinite(c)) sum = sum + c;
  }

  PathStrategy s_;
};

}  // namespace

std::unique_ptr<Integrator> MakePathIntegrator(const PathStrategy& strategy) {
  return std::make_unique<PathIntegrator>(strategy);
}

}  // namespace lanes
