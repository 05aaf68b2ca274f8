#include "bench/bench_inputs.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "core/error.h"
#include "geometry/mesh_file.h"
#include "harness/blob_mesh.h"
#include "harness/ray_sets.h"

namespace lanes::bench {

std::string SourceDir() {
  namespace fs = std::filesystem;
  // No compile definition carries the source directory into lanes_bench, but this file's own
  // path does: <source>/bench/bench_inputs.cc. A compiler cache that rewrites paths (ccache's
  // base_dir) makes it relative to the build directory, where the executable lives.
  fs::path file(__FILE__);
  if (file.is_relative()) {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    file = (ec ? fs::current_path() : exe.parent_path()) / file;
  }
  return file.parent_path().parent_path().lexically_normal().string();
}

std::string SharedDir() {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (const char* env = std::getenv("LANES_SHARED_DIR"); env && *env)
    return fs::is_directory(fs::path(env) / "scenes", ec) ? std::string(env) : std::string();
  // The shared folder lies beside the source tree.
  const fs::path shared = fs::path(SourceDir()).parent_path() / "shared";
  return fs::is_directory(shared / "scenes", ec) ? shared.string() : std::string();
}

std::vector<MeshSpec> BenchMeshes() {
  std::vector<MeshSpec> meshes;
  for (uint64_t n : {10000ull, 100000ull, 1000000ull, 4000000ull}) meshes.push_back({"blob-" + ShortCount(n), n, ""});
  const std::string shared = SharedDir();
  if (shared.empty()) return meshes;
  const std::pair<const char*, const char*> files[] = {
      {"teapot", "scenes/teapot/teapot.obj"},
      {"bunny", "scenes/bunny/stanford-bunny.obj"},
      {"dragon", "scenes/dragon/dragon_vrip.obj"},
  };
  for (const auto& [name, file] : files) {
    const std::string path = (std::filesystem::path(shared) / file).string();
    std::error_code ec;
    if (std::filesystem::is_regular_file(path, ec)) meshes.push_back({name, 0, path});
  }
  return meshes;
}

BenchSettings& Settings() {
  static BenchSettings settings;
  return settings;
}

double Median(std::vector<double> seconds) {
  if (seconds.empty()) return 0;
  std::sort(seconds.begin(), seconds.end());
  const size_t m = seconds.size();
  return m % 2 ? seconds[m / 2] : 0.5 * (seconds[m / 2 - 1] + seconds[m / 2]);
}

const MeshSoA& MeshInputs::mesh() {
  if (!mesh_) {
    if (spec_.triangles > 0) {
      mesh_.emplace(GenerateBlobMesh(spec_.triangles));
    } else {
      mesh_.emplace(LoadMeshFile(spec_.path));
      mesh_->name = spec_.name;
    }
  }
  return *mesh_;
}

const Accel& MeshInputs::accel(int bvh_width) {
  if (!accel_ || accel_width_ != bvh_width) {
    accel_.reset();  // free the old tree before building the next
    const MeshSoA* list[] = {&mesh()};
    accel_.emplace(Accel::Build(list, AccelOptions{bvh_width}));
    accel_width_ = bvh_width;
  }
  return *accel_;
}

void MeshInputs::MakeRays() {
  if (have_rays_) return;
  // Any tree gives the same hits; reuse the one built already if there is one.
  const Accel& tree = accel_ ? *accel_ : accel(2);
  const BenchSettings& s = Settings();
  const RaySets sets = MakeRaySets(mesh(), tree, s.width, s.height);
  for (RayKind kind : {RayKind::kPrimary, RayKind::kShadow, RayKind::kDiffuse}) {
    work_[int(kind)] = PrepareTraceWork(sets.Get(kind), kind);
    reference_[int(kind)] = ComputeReference(mesh(), work_[int(kind)], ReferenceBudget(mesh().TriangleCount()));
  }
  have_rays_ = true;
}

const TraceWork& MeshInputs::work(RayKind kind) {
  MakeRays();
  return work_[int(kind)];
}

const ReferenceSubset& MeshInputs::reference(RayKind kind) {
  MakeRays();
  return reference_[int(kind)];
}

#if defined(LANES_HAVE_EMBREE)

const EmbreeScene& MeshInputs::embree() {
  if (!embree_scene_) {
    if (!embree_device_) embree_device_ = std::make_unique<EmbreeDevice>(0);
    embree_scene_ = std::make_unique<EmbreeScene>(*embree_device_, mesh());
    embree_scene_->Commit();
  }
  return *embree_scene_;
}

double MeshInputs::EmbreeMrays(RayKind kind, int packet) {
  const auto key = std::make_pair(int(kind), packet);
  if (auto it = embree_mrays_.find(key); it != embree_mrays_.end()) return it->second;
  const EmbreeScene& scene = embree();
  const TraceWork& w = work(kind);
  TraceResults results;
  EmbreeTracePass(scene, w, packet, &results);
  const CheckResult check = CheckHits(
      reference(kind), w.occlusion(), [&](size_t ray, float* t, uint32_t* prim) { ResultOf(w, results, ray, t, prim); },
      kEmbreeTolerance);
  if (!check.ok) throw Error("Embree " + EmbreeCallName(packet, w.occlusion()) + " disagrees: " + check.message);
  const TraceTiming timing =
      TimePasses([&] { EmbreeTracePass(scene, w, packet, &results); }, w.rays, Settings().baseline_timing);
  return embree_mrays_[key] = timing.mrays_per_s;
}

#endif  // LANES_HAVE_EMBREE

MeshInputs& InputsFor(const MeshSpec& spec) {
  static std::unique_ptr<MeshInputs> current;
  if (!current || current->spec().name != spec.name) {
    current.reset();
    current = std::make_unique<MeshInputs>(spec);
  }
  return *current;
}

}  // namespace lanes::bench
