// The wavefront engine behind Nori's direct and path integrators. A bounce, for the whole
// batch of live paths, is a sequence of stages over work queues (work_queues.h), as in
// pbrt-v4's wavefront integrator: one closest-hit trace, sorting the hits into escaped
// paths and surface hits, emission where escaped paths and surface hits find it, the
// material stage (per surface hit an emitter sample into the shadow queue, then a BSDF
// sample with Russian roulette into the next bounce's paths), and one any-hit trace of the
// shadow queue. Each path owns its generator, so the stages draw every path's random
// numbers in the order one loop over the paths did.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/frame.h"
#include "render/assembly/scene.h"
#include "render/integrators/integrator.h"
#include "render/integrators/path_strategy.h"
#include "render/integrators/spawn_ray.h"
#include "render/integrators/work_queues.h"

namespace lanes {
namespace {

/// The power heuristic with β = 2 (Veach 1997, eq. 9.13) for a sample of density a
/// competing with a strategy of density b.
float PowerHeuristic(float a, float b) {
  const float a2 = a * a, b2 = b * b;
  return a2 > 0 ? a2 / (a2 + b2) : 0.0f;
}

/// Adds a contribution, dropping a non-finite one (a degenerate sample must not poison the pixel).
void Accumulate(Vec3& sum, Vec3 c) {
  if (IsFinite(c)) sum = sum + c;
}

/// What the sampling stages read at a surface hit: the path's slot and owner, the surface,
/// its shading frame, and the direction back along the segment in that frame.
struct ShadingPoint {
  uint32_t slot, owner;
  SurfacePoint sp;
  Frame frame;
  Vec3 wi;
};

inline ShadingPoint ShadingPointAt(const PathQueue& paths, const SurfaceHitQueue& surfaces, uint32_t i) {
  const uint32_t k = surfaces.slot[i];
  const SurfacePoint sp = surfaces.Surface(i);
  const Frame frame(sp.ns);
  return ShadingPoint{k, paths.owner[k], sp, frame, frame.ToLocal(-paths.rays.Get(k).direction)};
}

/// The material stage's arrays for one run of hits on one object (SampleMaterials).
struct MaterialScratch {
  std::vector<uint64_t> keys;  ///< (object << 32) | hit index, sorted
  std::vector<ShadingPoint> points;
  std::vector<Vec3> wi;
  std::vector<TexturePoint> at;
  // Emitter sampling: the run's points whose light sample carries light, and their queries.
  std::vector<uint32_t> lit;
  std::vector<LightSample> light;
  std::vector<Vec3> lit_wi, lit_wo, f;
  std::vector<TexturePoint> lit_at;
  std::vector<float> pdf;
  // BSDF sampling.
  std::vector<Vec2> u;
  std::vector<BsdfSample> sampled;
  std::vector<uint8_t> ok;
};

/// A thread's queues for the path wavefront.
struct PathBuffers {
  HitBatch hits;                 ///< closest hits of `paths`
  PathQueue paths, next_paths;   ///< this bounce's paths, and those that continue
  std::vector<uint32_t> escaped; ///< slots in `paths` of the segments that left the scene
  SurfaceHitQueue surfaces;      ///< the segments that reached a surface
  ShadowQueue shadow;            ///< the emitter samples' shadow rays
  MaterialScratch material;      ///< the material stage's arrays for one run of hits
};

class PathIntegrator final : public IntegratorWith<PathBuffers> {
 public:
  explicit PathIntegrator(PathStrategy strategy) : s_(std::move(strategy)) {}
  const char* name() const override { return s_.name.c_str(); }

 protected:
  uint64_t Radiance(const Scene& scene, const RayBatch& camera_rays, const TraceOptions& camera_trace,
                    std::span<SampleStream> samples, PathBuffers& b, std::span<Vec3> radiance) const override {
    std::fill(radiance.begin(), radiance.end(), Vec3(0.0f));
    b.paths.StartCamera(camera_rays);
    uint64_t traced = 0;
    for (int depth = 0; b.paths.size() > 0; ++depth) {
      traced += Bounce(scene, depth, depth == 0 ? camera_trace : TraceOptions{}, samples, b, radiance);
      std::swap(b.paths, b.next_paths);
    }
    return traced;
  }

 private:
  /// Traces the live paths' current segment (the depth-th, from 0) with `trace`, runs the
  /// stages, and leaves the paths that continue in b.next_paths. Returns the rays traced.
  uint64_t Bounce(const Scene& scene, int depth, const TraceOptions& trace, std::span<SampleStream> samples, PathBuffers& b,
                  std::span<Vec3> radiance) const {
    const PathQueue& paths = b.paths;
    scene.accel->Intersect(paths.rays, &b.hits, trace);
    SortHits(scene, paths, b.hits, &b.escaped, &b.surfaces);
    // Mitsuba's hide_emitters: emitters the camera sees directly are black; what they light is not.
    if (!(s_.hide_emitters && depth == 0)) {
      AddEscapedEmission(scene.lights, paths, b.escaped, radiance);
      AddSurfaceEmission(scene.lights, paths, b.surfaces, radiance);
    }
    SampleMaterials(scene, depth, paths, b.surfaces, samples, b.material, &b.shadow, &b.next_paths);
    TraceShadowRays(scene, &b.shadow);
    for (size_t j = 0; j < b.shadow.size(); ++j)
      if (!b.shadow.occluded[j]) Accumulate(radiance[b.shadow.owner[j]], b.shadow.value[j]);
    return paths.size() + b.shadow.size();
  }

  /// Stage: each path's segment goes to `escaped` (a miss) or `surfaces` (a hit, with the
  /// surface found there).
  static void SortHits(const Scene& scene, const PathQueue& paths, const HitBatch& hits,
                       std::vector<uint32_t>* escaped, SurfaceHitQueue* surfaces) {
    escaped->clear();
    surfaces->Reset(paths.size());
    for (size_t k = 0; k < paths.size(); ++k) {
      if (hits.prim[k] == kInvalidPrim) escaped->push_back(uint32_t(k));
      else surfaces->Push(uint32_t(k), scene.Surface(hits.prim[k], hits.u[k], hits.v[k]));
    }
  }

  /// Stage: the environment's emission along the segments that left the scene.
  void AddEscapedEmission(const LightSet& lights, const PathQueue& paths, std::span<const uint32_t> escaped,
                          std::span<Vec3> radiance) const {
    for (const uint32_t k : escaped) {
      const Vec3 dir = paths.rays.Get(k).direction;
      Vec3 gathered(0.0f);
      if (lights.HasEnvironment()) {
        const Vec3 le = lights.Background(dir);
        if (!IsBlack(le))
          gathered = le * EmissionWeight(paths.prev_delta[k] != 0, paths.prev_pdf[k], lights.BackgroundPdf(dir));
      }
      Accumulate(radiance[paths.owner[k]], paths.throughput[k] * gathered);
    }
  }

  /// Stage: the emission of the emissive surfaces the segments reached.
  void AddSurfaceEmission(const LightSet& lights, const PathQueue& paths, const SurfaceHitQueue& surfaces,
                          std::span<Vec3> radiance) const {
    for (size_t i = 0; i < surfaces.size(); ++i) {
      const uint32_t mesh = surfaces.mesh[i];
      if (!lights.IsEmissive(mesh)) continue;
      const uint32_t k = surfaces.slot[i];
      const Ray ray = paths.rays.Get(k);
      const Vec3 le = lights.AreaRadiance(mesh, surfaces.ns[i], -ray.direction);
      Vec3 gathered(0.0f);
      if (!IsBlack(le))
        gathered = le * EmissionWeight(paths.prev_delta[k] != 0, paths.prev_pdf[k],
                                       lights.AreaPdf(mesh, ray.origin, surfaces.p[i], surfaces.ns[i]));
      Accumulate(radiance[paths.owner[k]], paths.throughput[k] * gathered);
    }
  }

  /// Stage: at every surface hit, the emitter sample (non-delta surfaces) whose light,
  /// if it would add any, rides a shadow ray; then the BSDF sample, if the strategy goes
  /// on from there, whose survivors of Russian roulette are the next bounce's paths. The hits
  /// are shaded in runs on one object, so each run's BSDF is dispatched on its type once
  /// (Bsdf's batched calls) and its textures are looked up together. Each path draws from its
  /// own stream in the order one loop over the paths did, so the grouping changes no number.
  void SampleMaterials(const Scene& scene, int depth, const PathQueue& paths, const SurfaceHitQueue& surfaces,
                       std::span<SampleStream> samples, MaterialScratch& m, ShadowQueue* shadow,
                       PathQueue* next) const {
    const bool sample_emitters = s_.emitter_sampling && !scene.lights.empty() && Allows(depth + 2);
    const bool continue_paths = s_.bsdf_continuation && Allows(depth + 2);
    shadow->Reset(surfaces.size() * size_t(s_.emitter_samples));
    next->Reset(surfaces.size() * size_t(s_.bsdf_samples));
    // Hit indices sorted by object: (object << 32) | index.
    m.keys.resize(surfaces.size());
    for (size_t i = 0; i < surfaces.size(); ++i) m.keys[i] = uint64_t(surfaces.mesh[i]) << 32 | uint32_t(i);
    std::sort(m.keys.begin(), m.keys.end());
    for (size_t begin = 0; begin < m.keys.size();) {
      const uint32_t object = uint32_t(m.keys[begin] >> 32);
      size_t end = begin + 1;
      while (end < m.keys.size() && uint32_t(m.keys[end] >> 32) == object) ++end;
      const Bsdf& bsdf = scene.bsdfs[object];
      const bool delta = bsdf.IsDelta();
      const bool emitter = sample_emitters && !delta;
      const bool bounce = continue_paths && (!s_.delta_continuation_only || delta);
      if (emitter || bounce) {
        m.points.clear();
        m.wi.clear();
        m.at.clear();
        for (size_t r = begin; r < end; ++r) {
          m.points.push_back(ShadingPointAt(paths, surfaces, uint32_t(m.keys[r])));
          m.wi.push_back(m.points.back().wi);
          m.at.push_back(m.points.back().sp.TextureAt());
        }
        if (emitter)
          for (int j = 0; j < s_.emitter_samples; ++j) SampleEmitters(scene, paths, bsdf, samples, m, shadow);
        if (bounce)
          for (int j = 0; j < s_.bsdf_samples; ++j) SampleBsdfs(scene, depth, paths, bsdf, samples, m, next);
      }
      begin = end;
    }
    next->Close();
  }

  /// An emitter sample at each point of the run; pushes the shadow rays that would add light.
  void SampleEmitters(const Scene& scene, const PathQueue& paths, const Bsdf& bsdf, std::span<SampleStream> samples,
                      MaterialScratch& m, ShadowQueue* shadow) const {
    m.lit.clear();
    m.light.clear();
    m.lit_wi.clear();
    m.lit_wo.clear();
    m.lit_at.clear();
    for (uint32_t r = 0; r < m.points.size(); ++r) {
      const ShadingPoint& at = m.points[r];
      SampleStream& sample = samples[at.owner];
      const float u_select = sample.Next1D();
      const Vec2 u = sample.Next2D();
      const LightSample ls = scene.lights.Sample(at.sp.p, u_select, u);
      if (IsBlack(ls.value)) continue;
      m.lit.push_back(r);
      m.light.push_back(ls);
      m.lit_wi.push_back(at.wi);
      m.lit_wo.push_back(at.frame.ToLocal(ls.wi));
      m.lit_at.push_back(m.at[r]);
    }
    const size_t count = m.lit.size();
    m.f.resize(count);
    m.pdf.resize(count);
    bsdf.EvalBatch(m.lit_wi, m.lit_wo, m.lit_at, m.f);
    const bool mis = s_.emission == EmissionWeighting::kMis;
    if (mis) bsdf.PdfBatch(m.lit_wi, m.lit_wo, m.lit_at, m.pdf);
    // With n emitter and m BSDF samples a vertex, each estimate weighs 1/n, and MIS compares the
    // strategies' densities times their counts (Veach 1997, section 9.2).
    const float n = float(s_.emitter_samples), bsdf_count = float(s_.bsdf_samples);
    for (size_t k = 0; k < count; ++k) {
      const ShadingPoint& at = m.points[m.lit[k]];
      const LightSample& ls = m.light[k];
      const Vec3 wo = m.lit_wo[k];
      Vec3 c = paths.throughput[at.slot] * m.f[k] * (std::fabs(wo.z) * ls.value);
      if (mis && !ls.delta) c = c * PowerHeuristic(n * ls.pdf, bsdf_count * m.pdf[k]);
      c = c * (1.0f / n);
      if (IsBlack(c) || !IsFinite(c)) continue;
      const SurfacePoint& sp = at.sp;
      const Ray ray = std::isfinite(ls.distance) ? SpawnRayTo(sp, ls.wi, sp.p + ls.wi * ls.distance, scene.scale())
                                                 : SpawnRay(sp, ls.wi, scene.scale());
      shadow->Push(ray, at.owner, c);
    }
  }

  /// A BSDF sample at each point of the run, with Russian roulette from roulette_depth on;
  /// pushes the next segment of each path that survives.
  void SampleBsdfs(const Scene& scene, int depth, const PathQueue& paths, const Bsdf& bsdf,
                   std::span<SampleStream> samples, MaterialScratch& m, PathQueue* next) const {
    const size_t count = m.points.size();
    m.u.resize(count);
    m.sampled.resize(count);
    m.ok.resize(count);
    for (size_t r = 0; r < count; ++r) m.u[r] = samples[m.points[r].owner].Next2D();
    bsdf.SampleBatch(m.wi, m.u, m.at, m.sampled, m.ok);
    for (size_t r = 0; r < count; ++r) {
      if (!m.ok[r]) continue;
      const ShadingPoint& at = m.points[r];
      const BsdfSample& bs = m.sampled[r];
      Vec3 throughput = paths.throughput[at.slot] * bs.weight * (1.0f / float(s_.bsdf_samples));
      if (IsBlack(throughput) || !IsFinite(throughput)) continue;
      const float eta_scale = paths.eta_scale[at.slot] * bs.eta;
      if (depth + 1 >= s_.roulette_depth) {
        // Survive with probability ∝ throughput, undoing the radiance scaling of refraction
        // so paths inside glass are not killed for a factor that cancels on the way out.
        const float survive = std::min(MaxComponent(throughput) * eta_scale * eta_scale, 0.99f);
        if (!(samples[at.owner].Next1D() < survive)) continue;
        throughput = throughput / survive;
      }
      const Vec3 wo = at.frame.ToWorld(bs.wo);
      // The pdf goes on times the sample count, for the MIS weight where the segment finds emission.
      next->Push(PathItem{SpawnRay(at.sp, wo, scene.scale()), throughput, at.owner,
                          float(s_.bsdf_samples) * bs.pdf, bs.delta, eta_scale});
    }
  }

  /// Weight of emission reached by a ray of the given origin (emitter density light_pdf).
  float EmissionWeight(bool prev_delta, float prev_pdf, float light_pdf) const {
    switch (s_.emission) {
      case EmissionWeighting::kAlways: return 1.0f;
      case EmissionWeighting::kAfterDeltaOnly: return prev_delta ? 1.0f : 0.0f;
      case EmissionWeighting::kMis:
        return prev_delta ? 1.0f : PowerHeuristic(prev_pdf, float(s_.emitter_samples) * light_pdf);
    }
    return 0.0f;
  }

  bool Allows(int segments) const { return s_.max_depth < 0 || segments <= s_.max_depth; }

  PathStrategy s_;
};

}  // namespace

std::unique_ptr<Integrator> MakePathIntegrator(const PathStrategy& strategy) {
  return std::make_unique<PathIntegrator>(strategy);
}

}  // namespace lanes
