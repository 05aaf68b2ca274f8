#include "harness/bench_support.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unordered_map>

#include "harness/brute_force.h"
#include "core/error.h"
#include "core/rng.h"
#include "simd/simd_targets.h"

namespace lanes {
namespace {

// ---- Value noise for the generated mesh (no dependency, deterministic everywhere) -----------

float LatticeValue(int x, int y, int z, uint64_t seed) {
  const uint64_t h = MixBits(seed ^ (uint64_t(uint32_t(x)) * 0x9E3779B97F4A7C15ULL) ^
                             (uint64_t(uint32_t(y)) * 0xC2B2AE3D27D4EB4FULL) ^
                             (uint64_t(uint32_t(z)) * 0x165667B19E3779F9ULL));
  return float(h >> 40) * 0x1.0p-24f;
}

/// Quintic fade (Perlin 2002) so the surface has no creases along lattice planes.
float Fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

float ValueNoise(Vec3 p, uint64_t seed) {
  const float fx = std::floor(p.x), fy = std::floor(p.y), fz = std::floor(p.z);
  const int x = int(fx), y = int(fy), z = int(fz);
  const float tx = Fade(p.x - fx), ty = Fade(p.y - fy), tz = Fade(p.z - fz);
  auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
  float c[2][2];
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      c[dz][dy] = lerp(LatticeValue(x, y + dy, z + dz, seed), LatticeValue(x + 1, y + dy, z + dz, seed), tx);
  return lerp(lerp(c[0][0], c[0][1], ty), lerp(c[1][0], c[1][1], ty), tz);
}

/// Fractal sum of octaves in [0, 1]: large hills with ever finer detail, like eroded rock.
float Fbm(Vec3 p, int octaves, uint64_t seed) {
  float sum = 0, amplitude = 1, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * ValueNoise(p + Vec3(17.3f * float(o)), seed + uint64_t(o));
    norm += amplitude;
    amplitude *= 0.5f;
    p = p * 2.0f;
  }
  return sum / norm;
}

// ---- Small output helpers --------------------------------------------------------------------

void WriteTextAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  bool ok;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    ok = out && (out << text) && out.flush();
  }
  std::error_code ec;
  if (ok) std::filesystem::rename(tmp, path, ec);
  if (!ok || ec) {
    std::filesystem::remove(tmp, ec);
    throw Error(SourceLocation{path}, "cannot write file");
  }
}

std::string Format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

/// `text` as one word for a POSIX shell: in single quotes, each ' written as '\''.
std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (char ch : text) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::string Digits(uint64_t n) {
  std::string s = std::to_string(n), out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (i > 0 && (s.size() - i) % 3 == 0) out += ',';
    out += s[i];
  }
  return out;
}

constexpr RayKind kKinds[] = {RayKind::kPrimary, RayKind::kShadow, RayKind::kDiffuse};

}  // namespace

// ---- Generated meshes ----------------------------------------------------------------------

MeshSoA GenerateBlobMesh(uint64_t target_triangles, uint64_t seed) {
  const uint32_t n = uint32_t(std::max(1.0, std::round(std::sqrt(double(target_triangles) / 12.0))));
  const uint64_t side = uint64_t(n) + 1;
  MeshSoA mesh;
  mesh.name = "blob-" + ShortCount(target_triangles);

  // Vertices live on the integer lattice of the cube [0, n]^3's surface; keying them by their
  // lattice point shares the vertices along cube edges, which keeps the mesh watertight.
  std::unordered_map<uint64_t, uint32_t> index_of;
  index_of.reserve(size_t(6 * side * side));
  std::vector<uint32_t> lattice;  // a, b, c of each vertex, in first-use order
  auto vertex = [&](uint32_t a, uint32_t b, uint32_t c) {
    const uint64_t key = (uint64_t(a) * side + b) * side + c;
    auto [it, inserted] = index_of.emplace(key, uint32_t(lattice.size() / 3));
    if (inserted) lattice.insert(lattice.end(), {a, b, c});
    return it->second;
  };
  const uint64_t triangles = 12ull * n * n;
  mesh.i0.reserve(triangles);
  mesh.i1.reserve(triangles);
  mesh.i2.reserve(triangles);
  for (int axis = 0; axis < 3; ++axis) {
    const int u_axis = (axis + 1) % 3, v_axis = (axis + 2) % 3;
    for (uint32_t side_value : {0u, n}) {
      // (u, v, axis) is right-handed, so (i, j) order faces outwards on the far side only.
      const bool flip = side_value == 0;
      auto corner = [&](uint32_t i, uint32_t j) {
        uint32_t p[3];
        p[axis] = side_value;
        p[u_axis] = i;
        p[v_axis] = j;
        return vertex(p[0], p[1], p[2]);
      };
      for (uint32_t j = 0; j < n; ++j)
        for (uint32_t i = 0; i < n; ++i) {
          const uint32_t q00 = corner(i, j), q10 = corner(i + 1, j), q11 = corner(i + 1, j + 1),
                         q01 = corner(i, j + 1);
          const uint32_t tris[2][3] = {{q00, q10, q11}, {q00, q11, q01}};
          for (const auto& t : tris) {
            mesh.i0.push_back(t[0]);
            mesh.i1.push_back(flip ? t[2] : t[1]);
            mesh.i2.push_back(flip ? t[1] : t[2]);
          }
        }
    }
  }
  const size_t vertices = lattice.size() / 3;
  mesh.px.resize(vertices);
  mesh.py.resize(vertices);
  mesh.pz.resize(vertices);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, vertices, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k < r.end(); ++k) {
      // Equal-angle warp of the cube face makes the triangles about the same size everywhere.
      Vec3 d;
      for (int c = 0; c < 3; ++c) d[c] = std::tan((2.0f * float(lattice[3 * k + c]) / float(n) - 1.0f) * (0.25f * kPi));
      d = Normalize(d);
      const float radius = 1.0f + 1.2f * (Fbm(d * 1.5f + Vec3(5.0f), 8, seed) - 0.5f);
      mesh.px[k] = d.x * radius;
      mesh.py[k] = d.y * radius;
      mesh.pz[k] = d.z * radius;
    }
  });
  mesh.source_triangle.resize(mesh.i0.size());
  for (size_t i = 0; i < mesh.source_triangle.size(); ++i) mesh.source_triangle[i] = uint32_t(i);
  return mesh;
}

std::string ShortCount(uint64_t n) {
  if (n >= 1000000 && n % 1000000 == 0) return std::to_string(n / 1000000) + "M";
  if (n >= 1000 && n % 1000 == 0) return std::to_string(n / 1000) + "k";
  return std::to_string(n);
}

// ---- Timing ----------------------------------------------------------------------------------

TraceWork PrepareTraceWork(const RayBatch& rays, RayKind kind, size_t batch_size) {
  LANES_CHECK(batch_size > 0);
  TraceWork work;
  work.kind = kind;
  work.batch_size = batch_size;
  work.records = rays.size();
  for (size_t i = 0; i < rays.size(); ++i)
    if (IsValidRay(rays, i)) work.record.push_back(uint32_t(i));
  work.rays = work.record.size();
  work.batches.resize((work.rays + batch_size - 1) / batch_size);
  for (size_t b = 0; b < work.batches.size(); ++b) {
    const size_t begin = b * batch_size, end = std::min(work.rays, begin + batch_size);
    RayBatch& batch = work.batches[b];
    batch.Resize(end - begin);
    for (size_t k = begin; k < end; ++k) batch.Set(k - begin, rays.Get(work.record[k]));
  }
  return work;
}

void TracePass(const Accel& accel, const TraceWork& work, TraceKernel kernel, TraceResults* out) {
  const size_t n = work.batches.size();
  if (work.occlusion()) {
    out->occluded.resize(n);
    tbb::parallel_for(size_t(0), n, [&](size_t b) { accel.Occluded(work.batches[b], &out->occluded[b], kernel); });
  } else {
    out->hits.resize(n);
    tbb::parallel_for(size_t(0), n, [&](size_t b) { accel.Intersect(work.batches[b], &out->hits[b], kernel); });
  }
}

void ResultOf(const TraceWork& work, const TraceResults& results, size_t ray, float* t, uint32_t* prim) {
  const size_t b = ray / work.batch_size, k = ray % work.batch_size;
  if (work.occlusion()) {
    *t = std::numeric_limits<float>::infinity();
    *prim = results.occluded[b][k];
  } else {
    *t = results.hits[b].t[k];
    *prim = results.hits[b].prim[k];
  }
}

TraceTiming TimePasses(const std::function<void()>& pass, size_t rays, const TimingOptions& options) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> seconds;
  double total = 0;
  while (int(seconds.size()) < std::max(1, options.min_passes) || total < options.min_seconds) {
    const auto start = Clock::now();
    pass();
    seconds.push_back(std::chrono::duration<double>(Clock::now() - start).count());
    total += seconds.back();
  }
  std::sort(seconds.begin(), seconds.end());
  const size_t m = seconds.size();
  TraceTiming timing;
  timing.passes = int(m);
  timing.median_s = m % 2 ? seconds[m / 2] : 0.5 * (seconds[m / 2 - 1] + seconds[m / 2]);
  timing.min_s = seconds.front();
  timing.max_s = seconds.back();
  timing.total_s = total;
  timing.mrays_per_s = timing.median_s > 0 ? double(rays) / timing.median_s * 1e-6 : 0.0;
  return timing;
}

TraceTiming TimeTrace(const Accel& accel, const TraceWork& work, TraceKernel kernel,
                      TraceResults* results, const TimingOptions& options) {
  return TimePasses([&] { TracePass(accel, work, kernel, results); }, work.rays, options);
}

// ---- Checking --------------------------------------------------------------------------------

size_t ReferenceBudget(uint64_t triangles) {
  return size_t(std::clamp<double>(2e8 / double(std::max<uint64_t>(triangles, 1)), 16.0, 4096.0));
}

ReferenceSubset ComputeReference(const MeshSoA& mesh, const TraceWork& work, size_t max_rays) {
  ReferenceSubset ref;
  const size_t m = std::min(work.rays, max_rays);
  ref.rays.resize(m);
  // Evenly spread over the set, so every part of the image (and every batch) gets checked.
  for (size_t k = 0; k < m; ++k) ref.rays[k] = size_t(uint64_t(k) * work.rays / m);
  ref.t.resize(m);
  ref.prim.resize(m);
  const MeshSoA* meshes[] = {&mesh};
  tbb::parallel_for(size_t(0), m, [&](size_t k) {
    const Ray ray = work.Get(ref.rays[k]);
    if (work.occlusion()) {
      ref.t[k] = std::numeric_limits<float>::infinity();
      ref.prim[k] = BruteForceAny(meshes, ray) ? 1 : 0;
    } else {
      const TriangleHit h = BruteForceClosest(meshes, ray);
      ref.t[k] = h.t;
      ref.prim[k] = h.prim;
    }
  });
  return ref;
}

CheckResult CheckHits(const ReferenceSubset& reference, bool occlusion,
                      const std::function<void(size_t, float*, uint32_t*)>& got,
                      const CheckTolerance& tolerance) {
  CheckResult result;
  result.checked = reference.rays.size();
  std::string first;
  for (size_t k = 0; k < reference.rays.size(); ++k) {
    float t;
    uint32_t prim;
    got(reference.rays[k], &t, &prim);
    const float ref_t = reference.t[k];
    const uint32_t ref_prim = reference.prim[k];
    bool same;
    if (occlusion) {
      same = (prim != 0) == (ref_prim != 0);
    } else if (ref_prim == kInvalidPrim || prim == kInvalidPrim) {
      same = ref_prim == prim;
    } else {
      // The same triangle must give (nearly) the same distance; another triangle only at a tie.
      same = std::fabs(double(t) - double(ref_t)) <= tolerance.t_tolerance * std::max(1e-30, std::fabs(double(ref_t)));
    }
    if (same) continue;
    if (result.mismatches++ == 0) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "ray %zu: expected prim %u t %.9g, got prim %u t %.9g",
                    reference.rays[k], ref_prim, double(ref_t), prim, double(t));
      first = buf;
    }
  }
  result.ok = double(result.mismatches) <= tolerance.max_mismatch_fraction * double(result.checked);
  if (result.mismatches > 0)
    result.message = std::to_string(result.mismatches) + " of " + std::to_string(result.checked) +
                     " checked rays disagree with the reference; first: " + first;
  return result;
}

CheckResult CheckTrace(const TraceWork& work, const TraceResults& results, const ReferenceSubset& reference) {
  return CheckHits(reference, work.occlusion(), [&](size_t ray, float* t, uint32_t* prim) {
    ResultOf(work, results, ray, t, prim);
  });
}

std::vector<TraceKernel> AllTraceKernels(bool with_auto) {
  std::vector<TraceKernel> kernels = {TraceKernel::kSingle, TraceKernel::kPacket4, TraceKernel::kPacket8,
                                      TraceKernel::kPacket16, TraceKernel::kHybrid};
  if (with_auto) kernels.push_back(TraceKernel::kAuto);
  return kernels;
}

std::vector<std::string> RunQuickChecks(const QuickCheckOptions& options, int* configurations) {
  std::vector<std::string> failures;
  int count = 0;
  const MeshSoA mesh = GenerateBlobMesh(options.triangles);
  const MeshSoA* meshes[] = {&mesh};
  TraceWork work[3];
  ReferenceSubset reference[3];
  {
    const Accel accel = Accel::Build(meshes);
    const RaySets sets = MakeRaySets(mesh, accel, options.width, options.height);
    for (RayKind kind : kKinds) {
      const int k = int(kind);
      // Small batches, so that sets of a few thousand rays still span many batches.
      work[k] = PrepareTraceWork(sets.Get(kind), kind, 256);
      reference[k] = ComputeReference(mesh, work[k], work[k].rays);
    }
  }
  for (int bvh_width : kBvhWidths) {
    const Accel accel = Accel::Build(meshes, AccelOptions{bvh_width});
    for (const std::string& target : AvailableSimdTargetNames()) {
      LANES_CHECK(ForceSimdTarget(target));
      for (RayKind kind : kKinds)
        for (TraceKernel kernel : AllTraceKernels(true)) {
          TraceResults results;
          TracePass(accel, work[int(kind)], kernel, &results);
          const CheckResult check = CheckTrace(work[int(kind)], results, reference[int(kind)]);
          ++count;
          if (!check.ok)
            failures.push_back(std::string(RayKindName(kind)) + " rays, kernel " + TraceKernelName(kernel) +
                               ", BVH width " + std::to_string(bvh_width) + ", SIMD " + target + ": " +
                               check.message);
        }
    }
  }
  ForceSimdTarget("auto");
  if (configurations) *configurations = count;
  return failures;
}

// ---- SIMD width comparison -------------------------------------------------------------------

SimdBench PrepareSimdBench(const MeshSoA& mesh, const SimdTableOptions& options) {
  SimdBench bench;
  bench.mesh = &mesh;
  const MeshSoA* meshes[] = {&mesh};
  bench.accel.emplace(Accel::Build(meshes, AccelOptions{options.bvh_width}));
  const RaySets sets = MakeRaySets(mesh, *bench.accel, options.width, options.height, options.seed);
  for (RayKind kind : kKinds) {
    const int k = int(kind);
    bench.work[k] = PrepareTraceWork(sets.Get(kind), kind);
    bench.reference[k] = ComputeReference(mesh, bench.work[k], ReferenceBudget(mesh.TriangleCount()));
  }
  return bench;
}

SimdTable MeasureSimdTable(const SimdBench& bench, const SimdTableOptions& options) {
  SimdTable table;
  table.mesh = bench.mesh->name;
  table.triangles = bench.mesh->TriangleCount();
  table.width = options.width;
  table.height = options.height;
  table.bvh_width = bench.accel->stats().bvh_width;
  table.threads = tbb::this_task_arena::max_concurrency();
  for (const std::string& target : AvailableSimdTargetNames()) {
    LANES_CHECK(ForceSimdTarget(target));
    const SimdTarget active = ActiveSimdTarget();
    for (RayKind kind : kKinds) {
      const TraceWork& work = bench.work[int(kind)];
      for (TraceKernel kernel : AllTraceKernels(false)) {
        TraceResults results;
        TracePass(*bench.accel, work, kernel, &results);
        const CheckResult check = CheckTrace(work, results, bench.reference[int(kind)]);
        if (!check.ok) {
          ForceSimdTarget("auto");
          throw Error(std::string("check failed for ") + RayKindName(kind) + " rays, kernel " +
                      TraceKernelName(kernel) + ", SIMD " + target + ": " + check.message);
        }
        const TraceTiming timing = TimeTrace(*bench.accel, work, kernel, &results, options.timing);
        SimdTableRow row;
        row.target = target;
        row.target_name = active.name;
        row.lanes = active.float_lanes;
        row.kind = kind;
        row.kernel = kernel;
        row.mrays_per_s = timing.mrays_per_s;
        table.rows.push_back(row);
        if (options.progress) {
          char buf[160];
          std::snprintf(buf, sizeof buf, "%-7s %-8s %-8s %8.2f Mrays/s (%d passes)", target.c_str(),
                        RayKindName(kind), TraceKernelName(kernel), timing.mrays_per_s, timing.passes);
          options.progress(buf);
        }
      }
    }
  }
  ForceSimdTarget("auto");
  for (SimdTableRow& row : table.rows)
    for (const SimdTableRow& base : table.rows)
      if (base.target == "scalar" && base.kind == row.kind && base.kernel == row.kernel && base.mrays_per_s > 0)
        row.speedup_vs_scalar = row.mrays_per_s / base.mrays_per_s;
  return table;
}

std::string FormatSimdTable(const SimdTable& table) {
  const std::vector<TraceKernel> kernels = AllTraceKernels(false);
  std::string out = "SIMD width comparison: " + table.mesh + " (" + Digits(table.triangles) + " triangles), " +
                    std::to_string(table.width) + "x" + std::to_string(table.height) + " rays per kind, BVH width " +
                    std::to_string(table.bvh_width) + ", " + std::to_string(table.threads) + " threads\n";
  auto header = [&](const char* what) {
    std::string h = std::string(what) + "\n" + "kind     target    lanes";
    for (TraceKernel k : kernels) {
      char cell[32];
      std::snprintf(cell, sizeof cell, "%16s", TraceKernelName(k));
      h += cell;
    }
    return h + "\n";
  };
  auto row_prefix = [](const char* kind, const std::string& target, const std::string& lanes) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%-8s %-9s %5s", kind, target.c_str(), lanes.c_str());
    return std::string(buf);
  };
  auto find = [&](RayKind kind, const std::string& target, TraceKernel kernel) -> const SimdTableRow* {
    for (const SimdTableRow& r : table.rows)
      if (r.kind == kind && r.target == target && r.kernel == kernel) return &r;
    return nullptr;
  };
  std::vector<std::string> targets;
  for (const SimdTableRow& r : table.rows)
    if (std::find(targets.begin(), targets.end(), r.target) == targets.end()) targets.push_back(r.target);
  bool have_embree = false;
  for (const SimdTableRow& r : table.rows) have_embree |= std::isfinite(r.embree_mrays_per_s);

  out += header("Mrays/s (speed-up over scalar)");
  for (RayKind kind : kKinds) {
    for (const std::string& target : targets) {
      const SimdTableRow* first = find(kind, target, kernels[0]);
      if (!first) continue;
      out += row_prefix(RayKindName(kind), target, std::to_string(first->lanes));
      for (TraceKernel k : kernels) {
        const SimdTableRow* r = find(kind, target, k);
        char cell[32];
        if (r) std::snprintf(cell, sizeof cell, "%9.2f %5.2fx", r->mrays_per_s, r->speedup_vs_scalar);
        else std::snprintf(cell, sizeof cell, "%16s", "-");
        out += cell;
      }
      out += "\n";
    }
    if (have_embree) {
      out += row_prefix(RayKindName(kind), "embree", "-");
      for (TraceKernel k : kernels) {
        const SimdTableRow* r = find(kind, targets.empty() ? "" : targets[0], k);
        char cell[32];
        std::snprintf(cell, sizeof cell, "%9.2f %6s", r ? r->embree_mrays_per_s : 0.0, "");
        out += cell;
      }
      out += "\n";
    }
  }
  if (have_embree) {
    out += "\n" + header("lanes / Embree (speed ratio, > 1: lanes is faster)");
    for (RayKind kind : kKinds)
      for (const std::string& target : targets) {
        const SimdTableRow* first = find(kind, target, kernels[0]);
        if (!first) continue;
        out += row_prefix(RayKindName(kind), target, std::to_string(first->lanes));
        for (TraceKernel k : kernels) {
          const SimdTableRow* r = find(kind, target, k);
          char cell[32];
          std::snprintf(cell, sizeof cell, "%15.2fx", r ? r->vs_embree : 0.0);
          out += cell;
        }
        out += "\n";
      }
  }
  for (const std::string& note : table.embree_notes) out += "  " + note + "\n";
  return out;
}

void WriteSimdCsv(const std::string& path, const SimdTable& table) {
  std::string csv = "kind,target,hwy_target,lanes,kernel,mrays_per_s,speedup_vs_scalar,embree_mrays_per_s,vs_embree\n";
  auto number = [](double v) { return std::isfinite(v) ? Format("%.4f", v) : std::string(); };
  for (const SimdTableRow& r : table.rows) {
    csv += std::string(RayKindName(r.kind)) + "," + r.target + "," + r.target_name + "," + std::to_string(r.lanes) +
           "," + TraceKernelName(r.kernel) + "," + number(r.mrays_per_s) + "," + number(r.speedup_vs_scalar) + "," +
           number(r.embree_mrays_per_s) + "," + number(r.vs_embree) + "\n";
  }
  WriteTextAtomic(path, csv);
}

std::string SimdPlotCommand(const std::string& csv_path, const SimdTable& table) {
  const std::string title = "trace speed by simd target: " + table.mesh + ", " + Digits(table.triangles) +
                            " triangles, bvh" + std::to_string(table.bvh_width) + ", " +
                            std::to_string(table.threads) + " threads";
  return "/usr/bin/python3 tools/plot_simd.py " + ShellQuote(csv_path) + " --title " + ShellQuote(title);
}

}  // namespace lanes
