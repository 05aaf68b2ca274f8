#include "embree_baseline.h"

#if defined(LANES_HAVE_EMBREE)

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>

#include "core/error.h"

namespace lanes::bench {
namespace {

void OnEmbreeError(void*, RTCError code, const char* message) {
  std::fprintf(stderr, "embree error %d: %s\n", int(code), message ? message : "");
}

// Per-width Embree types and calls, so one template fills and reads every packet size.
template <int K>
struct Packet;
template <>
struct Packet<4> {
  using RayHit = RTCRayHit4;
  using Ray = RTCRay4;
  static void Intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect4(v, s, c, r); }
  static void Occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded4(v, s, c, r); }
};
template <>
struct Packet<8> {
  using RayHit = RTCRayHit8;
  using Ray = RTCRay8;
  static void Intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect8(v, s, c, r); }
  static void Occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded8(v, s, c, r); }
};
template <>
struct Packet<16> {
  using RayHit = RTCRayHit16;
  using Ray = RTCRay16;
  static void Intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect16(v, s, c, r); }
  static void Occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded16(v, s, c, r); }
};

/// Copies rays [begin, begin + n) of `batch` into lanes 0..n-1 of an Embree ray packet;
/// lanes past n get a harmless ray and valid = 0.
template <int K, typename RayK>
void FillPacket(const RayBatch& batch, size_t begin, size_t n, RayK* r, int* valid) {
  for (size_t j = 0; j < size_t(K); ++j) {
    const bool on = j < n;
    const size_t i = begin + (on ? j : 0);
    valid[j] = on ? -1 : 0;
    r->org_x[j] = batch.ox[i];
    r->org_y[j] = batch.oy[i];
    r->org_z[j] = batch.oz[i];
    r->dir_x[j] = batch.dx[i];
    r->dir_y[j] = batch.dy[i];
    r->dir_z[j] = batch.dz[i];
    r->tnear[j] = batch.tnear[i];
    r->tfar[j] = batch.tfar[i];
    r->time[j] = 0.0f;
    r->mask[j] = ~0u;
    r->id[j] = unsigned(j);
    r->flags[j] = 0;
  }
}

template <int K>
void TraceBatchPacket(RTCScene scene, const RayBatch& batch, bool occlusion, RTCIntersectContext* ctx,
                      HitBatch* hits, std::vector<uint8_t>* occluded) {
  const size_t n = batch.size();
  alignas(64) int valid[K];
  for (size_t begin = 0; begin < n; begin += K) {
    const size_t count = std::min(n - begin, size_t(K));
    if (occlusion) {
      alignas(64) typename Packet<K>::Ray r;
      FillPacket<K>(batch, begin, count, &r, valid);
      Packet<K>::Occluded(valid, scene, ctx, &r);
      for (size_t j = 0; j < count; ++j) (*occluded)[begin + j] = r.tfar[j] == -std::numeric_limits<float>::infinity();
    } else {
      alignas(64) typename Packet<K>::RayHit rh;
      FillPacket<K>(batch, begin, count, &rh.ray, valid);
      for (size_t j = 0; j < size_t(K); ++j) rh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
      Packet<K>::Intersect(valid, scene, ctx, &rh);
      for (size_t j = 0; j < count; ++j) {
        const bool hit = rh.hit.geomID[j] != RTC_INVALID_GEOMETRY_ID;
        hits->t[begin + j] = hit ? rh.ray.tfar[j] : std::numeric_limits<float>::infinity();
        hits->u[begin + j] = hit ? rh.hit.u[j] : 0.0f;
        hits->v[begin + j] = hit ? rh.hit.v[j] : 0.0f;
        hits->prim[begin + j] = hit ? rh.hit.primID[j] : kInvalidPrim;
      }
    }
  }
}

void TraceBatchSingle(RTCScene scene, const RayBatch& batch, bool occlusion, RTCIntersectContext* ctx,
                      HitBatch* hits, std::vector<uint8_t>* occluded) {
  for (size_t i = 0; i < batch.size(); ++i) {
    RTCRayHit rh;
    RTCRay& r = rh.ray;
    r.org_x = batch.ox[i];
    r.org_y = batch.oy[i];
    r.org_z = batch.oz[i];
    r.dir_x = batch.dx[i];
    r.dir_y = batch.dy[i];
    r.dir_z = batch.dz[i];
    r.tnear = batch.tnear[i];
    r.tfar = batch.tfar[i];
    r.time = 0.0f;
    r.mask = ~0u;
    r.id = unsigned(i);
    r.flags = 0;
    if (occlusion) {
      rtcOccluded1(scene, ctx, &r);
      (*occluded)[i] = r.tfar == -std::numeric_limits<float>::infinity();
    } else {
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, ctx, &rh);
      const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
      hits->t[i] = hit ? r.tfar : std::numeric_limits<float>::infinity();
      hits->u[i] = hit ? rh.hit.u : 0.0f;
      hits->v[i] = hit ? rh.hit.v : 0.0f;
      hits->prim[i] = hit ? rh.hit.primID : kInvalidPrim;
    }
  }
}

}  // namespace

std::string EmbreeCallName(int packet, bool occlusion) {
  return std::string(occlusion ? "rtcOccluded" : "rtcIntersect") + std::to_string(packet);
}

int EmbreePeerIndex(TraceKernel kernel, const double mrays[4]) {
  // The best of kEmbreeWidths[first..3] (the first on ties).
  auto best_from = [&](int first) {
    int best = first;
    for (int i = first + 1; i < 4; ++i)
      if (mrays[i] > mrays[best]) best = i;
    return best;
  };
  switch (kernel) {
    case TraceKernel::kSingle: return 0;
    case TraceKernel::kPacket4: return 1;
    case TraceKernel::kPacket8: return 2;
    case TraceKernel::kPacket16: return 3;
    case TraceKernel::kHybrid: return best_from(1);
    case TraceKernel::kAuto: return best_from(0);
  }
  return 0;
}

double EmbreePeer(TraceKernel kernel, const double mrays[4]) { return mrays[EmbreePeerIndex(kernel, mrays)]; }

std::string EmbreePeerRule() {
  return "Embree peers: single = rtcIntersect1/rtcOccluded1, packetK = rtcIntersectK/rtcOccludedK, "
         "hybrid = best Embree packet width, auto = best Embree figure";
}

EmbreeDevice::EmbreeDevice(int threads) {
  const std::string config = "threads=" + std::to_string(threads);
  device_ = rtcNewDevice(config.c_str());
  if (!device_) throw Error("cannot create an Embree device (" + config + ")");
  rtcSetDeviceErrorFunction(device_, OnEmbreeError, nullptr);
  rtcSetDeviceMemoryMonitorFunction(device_, &EmbreeDevice::OnMemory, this);
}

bool EmbreeDevice::OnMemory(void* device, ssize_t bytes, bool) {
  static_cast<EmbreeDevice*>(device)->allocated_ += int64_t(bytes);
  return true;  // never refuse an allocation
}

EmbreeDevice::~EmbreeDevice() { rtcReleaseDevice(device_); }

std::string EmbreeDevice::Describe() const {
  const auto version = rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_VERSION);
  std::string native;
  for (auto [p, name] : {std::pair{RTC_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED, "4"},
                         std::pair{RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED, "8"},
                         std::pair{RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED, "16"}})
    if (rtcGetDeviceProperty(device_, p)) native += (native.empty() ? "" : "/") + std::string(name);
  char buf[96];
  std::snprintf(buf, sizeof buf, "Embree %lld.%lld.%lld (native packets %s)", (long long)(version / 10000),
                (long long)(version / 100 % 100), (long long)(version % 100), native.empty() ? "none" : native.c_str());
  return buf;
}

EmbreeScene::EmbreeScene(const EmbreeDevice& device, const MeshSoA& mesh) : owner_(device), device_(device.get()) {
  scene_ = rtcNewScene(device_);
  if (!scene_) throw Error("cannot create an Embree scene");
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_MEDIUM);
  // Embree allocates these itself, with the padding its SIMD loads need past the end.
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.VertexCount()));
  auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                           3 * sizeof(unsigned), mesh.TriangleCount()));
  if (!v || !t) {
    rtcReleaseGeometry(geometry);
    rtcReleaseScene(scene_);
    throw Error("cannot allocate Embree buffers for " + mesh.name);
  }
  for (size_t i = 0; i < mesh.VertexCount(); ++i) {
    v[3 * i] = mesh.px[i];
    v[3 * i + 1] = mesh.py[i];
    v[3 * i + 2] = mesh.pz[i];
  }
  for (size_t i = 0; i < mesh.TriangleCount(); ++i) {
    t[3 * i] = mesh.i0[i];
    t[3 * i + 1] = mesh.i1[i];
    t[3 * i + 2] = mesh.i2[i];
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
}

EmbreeScene::~EmbreeScene() { rtcReleaseScene(scene_); }

double EmbreeScene::Commit() {
  const int64_t before = owner_.allocated_bytes();
  const auto start = std::chrono::steady_clock::now();
  rtcCommitScene(scene_);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  bvh_bytes_ = owner_.allocated_bytes() - before;
  const RTCError error = rtcGetDeviceError(device_);
  if (error != RTC_ERROR_NONE) throw Error("Embree commit failed with error " + std::to_string(int(error)));
  return ms;
}

void EmbreeTracePass(const EmbreeScene& scene, const TraceWork& work, int packet, TraceResults* out) {
  const size_t n = work.batches.size();
  const bool occlusion = work.occlusion();
  if (occlusion) out->occluded.resize(n);
  else out->hits.resize(n);
  tbb::parallel_for(size_t(0), n, [&](size_t b) {
    const RayBatch& batch = work.batches[b];
    HitBatch* hits = occlusion ? nullptr : &out->hits[b];
    std::vector<uint8_t>* occluded = occlusion ? &out->occluded[b] : nullptr;
    if (hits) hits->Resize(batch.size());
    if (occluded) occluded->resize(batch.size());
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    // Camera rays are coherent; Embree uses the hint to pick its packet traversal.
    ctx.flags = work.kind == RayKind::kPrimary ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                                               : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    switch (packet) {
      case 4: TraceBatchPacket<4>(scene.get(), batch, occlusion, &ctx, hits, occluded); break;
      case 8: TraceBatchPacket<8>(scene.get(), batch, occlusion, &ctx, hits, occluded); break;
      case 16: TraceBatchPacket<16>(scene.get(), batch, occlusion, &ctx, hits, occluded); break;
      default: TraceBatchSingle(scene.get(), batch, occlusion, &ctx, hits, occluded); break;
    }
  });
}

}  // namespace lanes::bench

#endif  // LANES_HAVE_EMBREE
