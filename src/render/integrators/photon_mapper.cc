// `photonmapper`: Jensen's photon mapping (Jensen 1996, "Global Illumination using Photon
// Maps") as Nori's course does it. Photons leave the emitters, are stored at every non-delta
// surface they reach and continue by BSDF sampling; a camera path follows delta lobes and, at
// its first non-delta surface, estimates the reflected radiance from the photons within the
// radius: Lr = Σ f(wi, ωp) Φp / (π r² · photons emitted).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>
#include <type_traits>
#include <cmath>
#include <limits>
#include <memory>

#include "core/frame.h"
#include "core/log.h"
#include "core/rng.h"
#include "render/assembly/scene.h"
#include "render/integrators/integrator.h"
#include "render/integrators/photon_density.h"
#include "render/integrators/photon_map.h"
#include "render/integrators/spawn_ray.h"
#include "render/integrators/work_queues.h"
#include "scene/property_list.h"

namespace lanes {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
constexpr uint32_t kPhotonsPerChunk = 1024;  // photons emitted by one task, traced as one batch
constexpr uint32_t kChunksPerWave = 64;      // tasks between checks of the stored count
constexpr int kMaxPhotonBounces = 64;

/// The photons one chunk of emitted photons leaves behind; depends only on the chunk index.
std::vector<Photon> TraceChunk(const Scene& scene, uint64_t chunk) {
  std::vector<Photon> stored;
  RayBatch rays;
  rays.Resize(kPhotonsPerChunk);
  std::vector<Vec3> power(kPhotonsPerChunk);
  std::vector<Pcg32> rngs;
  rngs.reserve(kPhotonsPerChunk);
  for (uint32_t j = 0; j < kPhotonsPerChunk; ++j) {
    Pcg32 rng = SampleRng(0x9407095ull, chunk, j);
    const float u_select = rng.NextFloat();
    const Vec2 u_position(rng.NextFloat(), rng.NextFloat());
    const Vec2 u_direction(rng.NextFloat(), rng.NextFloat());
    const PhotonSample ps = scene.lights.SamplePhoton(u_select, u_position, u_direction);
    power[j] = ps.power;
    // Photons start on the light's surface: skip its own triangle like any secondary ray.
    const float tnear = SecondaryRayEpsilon(ps.origin, scene.scale());
    rays.Set(j, Ray{ps.origin, ps.direction, tnear, IsBlack(ps.power) ? -1.0f : kInfinity});
    rngs.push_back(rng);
  }
  std::vector<uint32_t> slot(kPhotonsPerChunk);
  for (uint32_t j = 0; j < kPhotonsPerChunk; ++j) slot[j] = j;
  HitBatch hits;
  for (int bounce = 0; !slot.empty() && bounce < kMaxPhotonBounces; ++bounce) {
    scene.accel->Intersect(rays, &hits);
    RayBatch next_rays;
    next_rays.Resize(slot.size());
    size_t live = 0;
    std::vector<uint32_t> next_slot;
    for (size_t k = 0; k < slot.size(); ++k) {
      if (hits.prim[k] == kInvalidPrim) continue;
      const uint32_t j = slot[k];
      const Vec3 dir(rays.dx[k], rays.dy[k], rays.dz[k]);
      const SurfacePoint sp = scene.Surface(hits.prim[k], hits.u[k], hits.v[k]);
      const Bsdf& bsdf = scene.bsdfs[sp.mesh];
      if (!bsdf.IsDelta() && IsFinite(sp.p)) stored.push_back(Photon{sp.p, -dir, power[j]});
      const Frame frame(sp.ns);
      BsdfSample bs;
      Pcg32& rng = rngs[j];
      if (!bsdf.Sample(frame.ToLocal(-dir), Vec2(rng.NextFloat(), rng.NextFloat()), sp.TextureAt(), &bs)) continue;
      // Flux is not scaled by the (η_i/η_t)² that radiance picks up crossing an interface.
      Vec3 next_power = power[j] * bs.weight * (bs.eta * bs.eta);
      if (bounce >= 2) {
        const float survive = std::min(MaxComponent(next_power) / std::max(MaxComponent(power[j]), 1e-30f), 0.99f);
        if (!(rng.NextFloat() < survive)) continue;
        next_power = next_power / survive;
      }
      if (IsBlack(next_power) || !IsFinite(next_power)) continue;
      power[j] = next_power;
      const Vec3 wo = frame.ToWorld(bs.wo);
      next_rays.Set(live++, SpawnRay(sp, wo, scene.scale()));
      next_slot.push_back(j);
    }
    next_rays.Resize(live);
    rays = std::move(next_rays);
    slot = std::move(next_slot);
  }
  return stored;
}

/// Traces wave chunks first .. first + kChunksPerWave − 1 and appends their photons to *all in
/// chunk order: this rank traces chunk k of the wave when k % ranks.size() == ranks.rank(), and
/// the ranks exchange what they stored.
void AppendWave(const Scene& scene, const RankGroup& ranks, uint64_t first, std::vector<Photon>* all) {
  const uint32_t size = uint32_t(ranks.size()), rank = uint32_t(ranks.rank());
  std::vector<uint32_t> mine;
  for (uint32_t k = rank; k < kChunksPerWave; k += size) mine.push_back(k);
  std::vector<std::vector<Photon>> traced(mine.size());
  tbb::parallel_for(size_t(0), mine.size(), [&](size_t i) { traced[i] = TraceChunk(scene, first + mine[i]); });
  if (size == 1) {
    for (const auto& chunk : traced) all->insert(all->end(), chunk.begin(), chunk.end());
    return;
  }
  // This rank's chunks as [count, photons...] in increasing k.
  static_assert(std::is_trivially_copyable_v<Photon>);
  std::vector<std::byte> packed;
  for (const auto& chunk : traced) {
    const uint64_t count = chunk.size();
    const auto* c = reinterpret_cast<const std::byte*>(&count);
    packed.insert(packed.end(), c, c + sizeof count);
    const auto* p = reinterpret_cast<const std::byte*>(chunk.data());
    packed.insert(packed.end(), p, p + chunk.size() * sizeof(Photon));
  }
  const std::vector<std::vector<std::byte>> gathered = ranks.AllGather(packed);
  std::vector<size_t> cursor(size, 0);
  for (uint32_t k = 0; k < kChunksPerWave; ++k) {
    const std::vector<std::byte>& from = gathered[k % size];
    size_t& at = cursor[k % size];
    uint64_t count = 0;
    LANES_CHECK(at + sizeof count <= from.size());
    std::memcpy(&count, from.data() + at, sizeof count);
    at += sizeof count;
    LANES_CHECK(count <= (from.size() - at) / sizeof(Photon));
    const size_t old = all->size();
    all->resize(old + count);
    std::memcpy(all->data() + old, from.data() + at, count * sizeof(Photon));
    at += count * sizeof(Photon);
  }
}

/// A thread's buffers for the camera paths: they follow delta lobes to a photon lookup.
struct PhotonMapperBuffers {
  HitBatch hits;                ///< closest hits of `paths`
  PathQueue paths, next_paths;  ///< this bounce's paths, and those that continue
  PhotonGatherScratch gather;   ///< the density estimates' arrays
};

class PhotonMapper final : public IntegratorWith<PhotonMapperBuffers> {
 public:
  PhotonMapper(uint64_t photon_count, float radius) : photon_count_(photon_count), requested_radius_(radius) {}
  const char* name() const override { return "photonmapper"; }

  void Preprocess(const Scene& scene, const RankGroup& ranks) override {
    const float radius = requested_radius_ > 0 ? requested_radius_ : scene.scale() / 500.0f;  // Nori's default
    std::vector<Photon> all;
    emitted_ = 0;
    // Emit whole waves of chunks until enough photons are stored; which chunks run depends
    // only on the counts, so the map is the same for any thread count. Across ranks, each
    // rank traces every size()-th chunk of a wave and all ranks gather the wave in chunk
    // order, so the map is also the same for any rank count.
    for (uint64_t first = 0; !scene.lights.empty() && all.size() < photon_count_; first += kChunksPerWave) {
      AppendWave(scene, ranks, first, &all);
      emitted_ += uint64_t(kChunksPerWave) * kPhotonsPerChunk;
      // A scene where few or no photons land (lights facing away, a tiny object) must not
      // loop for ever: give up after 64 photons emitted per one asked for, or a million
      // emitted with none stored.
      if (all.size() < photon_count_ && (emitted_ >= 64 * photon_count_ || (all.empty() && emitted_ >= (1u << 20)))) {
        if (ranks.rank() == 0)
          Warn("photonmapper: stored " + std::to_string(all.size()) + " of " + std::to_string(photon_count_) +
               " photons after emitting " + std::to_string(emitted_) + "; rendering with those");
        break;
      }
    }
    map_ = std::make_unique<PhotonMap>(std::move(all), radius);
  }

 protected:
  uint64_t Radiance(const Scene& scene, const RayBatch& camera_rays, const TraceOptions& camera_trace,
                    std::span<SampleStream> samples, PhotonMapperBuffers& b, std::span<Vec3> radiance) const override {
    std::fill(radiance.begin(), radiance.end(), Vec3(0.0f));
    b.paths.StartCamera(camera_rays);
    const double density_scale = map_ && emitted_ > 0 ? 1.0 / (kPi * double(map_->radius()) * map_->radius() * double(emitted_)) : 0.0;
    uint64_t traced = 0;
    for (int depth = 0; b.paths.size() > 0; ++depth) {
      const PathQueue& cur = b.paths;
      PathQueue& next = b.next_paths;
      scene.accel->Intersect(cur.rays, &b.hits, depth == 0 ? camera_trace : TraceOptions{});
      traced += cur.size();
      next.Reset(cur.size());
      for (size_t k = 0; k < cur.size(); ++k) {
        const uint32_t owner = cur.owner[k];
        const Vec3 dir = cur.rays.Get(k).direction;
        Vec3 add(0.0f);
        if (b.hits.prim[k] == kInvalidPrim) {
          add = scene.lights.Background(dir);
        } else {
          const SurfacePoint sp = scene.Surface(b.hits.prim[k], b.hits.u[k], b.hits.v[k]);
          add = scene.lights.AreaRadiance(sp.mesh, sp.ns, -dir);
          const Bsdf& bsdf = scene.bsdfs[sp.mesh];
          const Frame frame(sp.ns);
          const Vec3 wi = frame.ToLocal(-dir);
          if (!bsdf.IsDelta()) {
            if (map_) add = add + GatherPhotons(*map_, bsdf, frame, wi, sp, b.gather) * float(density_scale);
          } else if (depth + 1 < kMaxPhotonBounces) {
            SampleStream& sample = samples[owner];
            BsdfSample bs;
            if (bsdf.Sample(wi, sample.Next2D(), sp.TextureAt(), &bs)) {
              Vec3 t = cur.throughput[k] * bs.weight;
              const bool survives = depth < 3 || sample.Next1D() < 0.95f;  // Nori's whitted-style roulette
              if (depth >= 3) t = t / 0.95f;
              if (survives && !IsBlack(t) && IsFinite(t)) {
                PathItem item;
                item.ray = SpawnRay(sp, frame.ToWorld(bs.wo), scene.scale());
                item.throughput = t;
                item.owner = owner;
                next.Push(item);
              }
            }
          }
        }
        const Vec3 c = cur.throughput[k] * add;
        if (IsFinite(c)) radiance[owner] = radiance[owner] + c;
      }
      next.Close();
      std::swap(b.paths, b.next_paths);
    }
    return traced;
  }

 private:
  uint64_t photon_count_;
  float requested_radius_;
  uint64_t emitted_ = 0;
  std::unique_ptr<PhotonMap> map_;
};

}  // namespace

std::unique_ptr<Integrator> MakePhotonMapper(const PropertyList& props) {
  const int count = props.GetInteger("photonCount", 1000000);
  if (count < 1 || count > (1 << 28))
    throw Error(props.Has("photonCount") ? props.LocationOf("photonCount") : props.object_location(),
                "'photonCount' must be between 1 and 268435456, got " + std::to_string(count));
  const float radius = props.GetFloat("photonRadius", 0.0f);
  if (!(radius >= 0) || !std::isfinite(radius))
    throw Error(props.LocationOf("photonRadius"), "'photonRadius' must be 0 (automatic) or positive");
  return std::make_unique<PhotonMapper>(uint64_t(count), radius);
}

}  // namespace lanes
