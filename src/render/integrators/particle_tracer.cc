#include "render/integrators/particle_tracer.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/error.h"
#include "core/frame.h"
#include "core/rng.h"
#include "core/timer.h"
#include "render/assembly/scene.h"
#include "render/integrators/shading_frame.h"
#include "render/integrators/spawn_ray.h"

namespace lanes {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
/// Light paths per work unit: a unit's paths travel together as one wavefront.
constexpr uint64_t kPathsPerUnit = 1024;
/// Units in flight at once; their splats are added to the film in unit order after each wave.
constexpr uint64_t kUnitsPerWave = 64;

/// A contribution landing at film position (x, y), in pixels.
struct Splat {
  float x, y;
  Vec3 value;
};

/// The perspective camera seen from the scene: where a world point projects on the film, and
/// the sensor importance there (Veach's We for a pinhole: 1 / (A·cos³θ) per unit solid angle,
/// A the image's area on the plane at distance 1, here in pixels per unit of that area).
struct Projection {
  Vec3 origin;
  double inv[12];  // world to camera, 3 x 4
  float tan_half = 1, aspect = 1, ppx = 0, ppy = 0, near_clip = 0, far_clip = 0;
  int width = 1, height = 1;
  float pixels_per_area = 1;  // W·H / A

  explicit Projection(const PerspectiveCamera& c) {
    origin = c.to_world().ApplyPoint(Vec3(0, 0, 0));
    const Matrix4& m = c.to_world().inverse_matrix();
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 4; ++k) inv[4 * r + k] = m(r, k);
    width = c.width();
    height = c.height();
    tan_half = std::tan(0.5f * c.fov() * kPi / 180.0f);
    aspect = float(width) / float(height);
    ppx = c.principal_point_offset().x;
    ppy = c.principal_point_offset().y;
    near_clip = c.near_clip();
    far_clip = c.far_clip();
    const float area = 2 * tan_half * (2 * tan_half / aspect);
    pixels_per_area = float(width) * float(height) / area;
  }
  /// The camera-space direction of world direction d from the camera.
  Vec3 CameraDirection(Vec3 d) const {
    return Vec3(float(inv[0] * d.x + inv[1] * d.y + inv[2] * d.z), float(inv[4] * d.x + inv[5] * d.y + inv[6] * d.z),
                float(inv[8] * d.x + inv[9] * d.y + inv[10] * d.z));
  }
  /// The film position of camera-space direction v (the inverse of GenerateRay's mapping)
  /// and the importance factor W·H / (A·cos³θ); false when v misses the image.
  bool Film(Vec3 v, Vec2* pos, float* importance) const {
    if (!(v.z > 0)) return false;
    const float x = v.x / v.z, y = v.y / v.z;
    const float u = 0.5f * (1.0f - x / tan_half) - ppx, w = 0.5f * (1.0f - y * aspect / tan_half) - ppy;
    if (!(u >= 0 && u < 1 && w >= 0 && w < 1)) return false;
    *pos = Vec2(u * float(width), w * float(height));
    const float cos_theta = v.z / Length(v);
    *importance = pixels_per_area / (cos_theta * cos_theta * cos_theta);
    return true;
  }
};

/// Traces light paths [first, first + count) and appends their unoccluded splats, in path
/// order within each bounce, to *splats. Returns the rays traced.
uint64_t TraceUnit(const Scene& scene, const ParticleTracerOptions& opt, const Projection& cam, uint64_t seed,
                   uint64_t unit, uint64_t count, float scale, std::vector<Splat>* splats) {
  const int max_depth = opt.max_depth;
  const auto depth_ok = [max_depth](int depth) { return max_depth < 0 || depth <= max_depth; };
  std::vector<Pcg32> rngs;
  std::vector<Vec3> power, start;
  RayBatch rays, shadow;
  std::vector<Splat> pending;  // one per shadow ray
  rays.Resize(count);
  uint64_t traced = 0;
  const auto flush_shadow = [&] {
    if (pending.empty()) return;
    shadow.Resize(pending.size());
    std::vector<uint8_t> occluded;
    scene.accel->Occluded(shadow, &occluded);
    traced += pending.size();
    for (size_t k = 0; k < pending.size(); ++k)
      if (!occluded[k]) splats->push_back(pending[k]);
    pending.clear();
  };
  const auto add_shadow = [&](const Ray& r, const Splat& s) {
    shadow.Resize(pending.size() + 1);
    shadow.Set(pending.size(), r);
    pending.push_back(s);
  };
  for (uint64_t i = 0; i < count; ++i) {
    Pcg32 rng = SampleRng(seed, unit, i);
    // Emitters the camera sees: an emitter sample from the camera's position (depth 1).
    const float sel = rng.NextFloat();
    const Vec2 ue(rng.NextFloat(), rng.NextFloat());
    if (!opt.hide_emitters && depth_ok(1)) {
      const LightSample ls = scene.lights.Sample(cam.origin, sel, ue);
      Vec2 pos;
      float importance;
      const Vec3 v = cam.CameraDirection(ls.wi);
      if (!ls.delta && ls.pdf > 0 && !IsBlack(ls.value) && cam.Film(v, &pos, &importance)) {
        const float to_near = cam.near_clip * Length(v) / v.z;
        const float end = std::isinf(ls.distance) ? kInfinity : ShadowRayEnd(ls.distance);
        if (end > to_near) add_shadow(Ray{cam.origin, ls.wi, to_near, end}, Splat{pos.x, pos.y, ls.value * importance});
      }
    }
    const float u_select = rng.NextFloat();
    const Vec2 u_position(rng.NextFloat(), rng.NextFloat());
    const Vec2 u_direction(rng.NextFloat(), rng.NextFloat());
    const PhotonSample ps = scene.lights.SamplePhoton(u_select, u_position, u_direction);
    const float tnear = SecondaryRayEpsilon(ps.origin, scale);
    const bool live = !IsBlack(ps.power) && IsFinite(ps.power) && depth_ok(2);
    rays.Set(i, Ray{ps.origin, ps.direction, tnear, live ? kInfinity : -1.0f});
    power.push_back(ps.power);
    start.push_back(ps.power);
    rngs.push_back(rng);
  }
  flush_shadow();
  std::vector<uint32_t> slot(count);
  for (uint32_t j = 0; j < count; ++j) slot[j] = j;
  HitBatch hits;
  // depth: segments from the camera of a connection from this bounce's vertices.
  for (int depth = 2; !slot.empty() && depth_ok(depth); ++depth) {
    scene.accel->Intersect(rays, &hits);
    traced += slot.size();
    RayBatch next_rays;
    next_rays.Resize(slot.size());
    size_t live = 0;
    std::vector<uint32_t> next_slot;
    for (size_t k = 0; k < slot.size(); ++k) {
      if (hits.prim[k] == kInvalidPrim || !(rays.tfar[k] >= 0)) continue;
      const uint32_t j = slot[k];
      const Vec3 dir(rays.dx[k], rays.dy[k], rays.dz[k]);
      const SurfacePoint sp = scene.Surface(hits.prim[k], hits.u[k], hits.v[k]);
      if (!IsFinite(sp.p)) continue;
      const Bsdf& bsdf = scene.bsdfs[sp.mesh];
      const BsdfShading shading(bsdf, sp);
      const Frame& frame = shading.frame;
      const Vec3 wi = frame.ToLocal(-dir);  // towards where the light came from
      if (!bsdf.IsDelta()) {
        // Connect to the camera: β·f·|cos θx|/r² times the sensor importance.
        const Vec3 to_cam = cam.origin - sp.p;
        const float r = Length(to_cam);
        const Vec3 wc = to_cam / r;
        const Vec3 v = cam.CameraDirection(-wc);
        Vec2 pos;
        float importance;
        if (r > 0 && cam.Film(v, &pos, &importance) && v.z * r >= cam.near_clip * Length(v) &&
            v.z * r <= cam.far_clip * Length(v)) {
          const Vec3 wo = frame.ToLocal(wc);
          const Vec3 f = bsdf.Eval(wi, wo, shading.at);
          const Vec3 value = power[j] * f * (std::fabs(wo.z) / (r * r) * importance);
          if (!IsBlack(value) && IsFinite(value)) add_shadow(SpawnRayTo(sp, wc, cam.origin, scale), Splat{pos.x, pos.y, value});
        }
      }
      if (!depth_ok(depth + 1)) continue;
      BsdfSample bs;
      Pcg32& rng = rngs[j];
      if (!bsdf.Sample(wi, Vec2(rng.NextFloat(), rng.NextFloat()), shading.at, &bs)) continue;
      // Importance, like flux, is not scaled by the (η_i/η_t)² radiance picks up.
      Vec3 next_power = power[j] * bs.weight * (bs.eta * bs.eta);
      if (depth - 1 >= opt.rr_depth) {
        const float q = std::min(MaxComponent(next_power) / std::max(MaxComponent(start[j]), 1e-30f), 0.95f);
        if (!(rng.NextFloat() < q)) continue;
        next_power = next_power / q;
      }
      if (IsBlack(next_power) || !IsFinite(next_power)) continue;
      power[j] = next_power;
      next_rays.Set(live++, SpawnRay(sp, frame.ToWorld(bs.wo), scale));
      next_slot.push_back(j);
    }
    flush_shadow();
    next_rays.Resize(live);
    rays = std::move(next_rays);
    slot = std::move(next_slot);
  }
  return traced;
}

}  // namespace

uint64_t ParticleTracer::Li(const Scene&, const RayBatch&, const TraceOptions&, std::span<SampleStream>, IntegratorScratch&,
                            std::span<Vec3>) const {
  throw Error("the particle tracer (ptracer) renders whole frames on one process, not tiles of camera rays");
}

RenderResult ParticleTracer::RenderFrame(const Scene& scene, const RenderOptions& options) const {
  Timer timer;
  if (scene.camera.kind() != CameraKind::kPerspective)
    throw Error("the particle tracer (ptracer) needs a perspective camera");
  if (options.aovs.any()) throw Error("the particle tracer (ptracer) renders no AOVs (--aov)");
  const Projection cam(scene.camera.perspective());
  const int w = cam.width, h = cam.height;
  const PixelWindow window = options.crop.empty() ? scene.film.CropWindow(w, h) : options.crop;
  if (window.x0 < 0 || window.y0 < 0 || window.x1 > w || window.y1 > h || window.empty())
    throw Error("crop window does not lie in the " + std::to_string(w) + "x" + std::to_string(h) + " frame");
  RenderResult result;
  result.width = w;
  result.height = h;
  result.spp = options.spp > 0 ? options.spp : scene.sampler.sample_count;
  result.window = window;
  const uint64_t paths = uint64_t(result.spp) * uint64_t(w) * uint64_t(h);
  const uint64_t units = (paths + kPathsPerUnit - 1) / kPathsPerUnit;
  // Every path's share of the image: the estimate is the mean over all paths.
  const double per_path = 1.0 / double(paths);
  std::vector<double> sums(3 * size_t(w) * h, 0.0);
  const ReconstructionFilter& filter = scene.filter;
  const float radius = filter.radius();
  const auto add = [&](const Splat& s) {
    // The filter over the pixel centres it reaches, normalised to add the splat's value.
    const float px = s.x - 0.5f, py = s.y - 0.5f;
    const int x0 = std::max(0, int(std::ceil(px - radius))), x1 = std::min(w - 1, int(std::floor(px + radius)));
    const int y0 = std::max(0, int(std::ceil(py - radius))), y1 = std::min(h - 1, int(std::floor(py + radius)));
    double total = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) total += double(filter.Eval(float(x) - px)) * filter.Eval(float(y) - py);
    if (!(std::fabs(total) > 0)) return;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double wgt = double(filter.Eval(float(x) - px)) * filter.Eval(float(y) - py) / total * per_path;
        double* dst = &sums[3 * (size_t(y) * w + x)];
        dst[0] += wgt * s.value.x;
        dst[1] += wgt * s.value.y;
        dst[2] += wgt * s.value.z;
      }
  };
  std::vector<std::vector<Splat>> wave(kUnitsPerWave);
  std::vector<uint64_t> wave_rays(kUnitsPerWave);
  for (uint64_t u0 = 0; u0 < units; u0 += kUnitsPerWave) {
    if (options.cancel && options.cancel->load(std::memory_order_relaxed)) {
      result.cancelled = true;
      break;
    }
    const uint64_t u1 = std::min(units, u0 + kUnitsPerWave);
    tbb::parallel_for(u0, u1, [&](uint64_t u) {
      const uint64_t first = u * kPathsPerUnit, count = std::min(kPathsPerUnit, paths - first);
      wave[u - u0].clear();
      wave_rays[u - u0] = TraceUnit(scene, options_, cam, options.seed, u, count, scene.scale(), &wave[u - u0]);
    });
    for (uint64_t u = u0; u < u1; ++u) {
      for (const Splat& s : wave[u - u0]) add(s);
      result.rays += wave_rays[u - u0];
    }
    if (options.progress) options.progress(double(u1) / double(units));
  }
  result.rgb.assign(3 * size_t(window.width()) * window.height(), 0.0f);
  for (int y = 0; y < window.height(); ++y)
    for (int x = 0; x < window.width(); ++x)
      for (int c = 0; c < 3; ++c)
        result.rgb[3 * (size_t(y) * window.width() + x) + c] =
            float(sums[3 * (size_t(y + window.y0) * w + x + window.x0) + c]);
  result.tiles = 1;
  result.complete_tiles = result.cancelled ? 0 : 1;
  result.render_ms = timer.Milliseconds();
  return result;
}

}  // namespace lanes
