// --mesh-load-table: the same mesh loaded from OBJ, binary PLY (both byte orders), ascii PLY
// and .serialized, each written here from the OBJ's triangles, with the load time of each
// against the OBJ's.

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench/bench_modes.h"
#include "core/error.h"
#include "core/timer.h"
#include "geometry/mesh_file.h"
#include "geometry/serialized_reader.h"

namespace lanes::bench {
namespace {

template <typename T>
void Put(std::string* out, T value, bool big) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if (big) std::reverse(b, b + sizeof(T));
  out->append(b, sizeof(T));
}

std::string PlyBytes(const MeshSoA& m, const char* format) {
  std::string out = "ply\nformat " + std::string(format) + " 1.0\nelement vertex " + std::to_string(m.VertexCount()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                    std::to_string(m.TriangleCount()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  const bool ascii = std::strcmp(format, "ascii") == 0, big = std::strcmp(format, "binary_big_endian") == 0;
  char line[128];
  for (size_t i = 0; i < m.VertexCount(); ++i) {
    if (ascii) {
      std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", m.px[i], m.py[i], m.pz[i]);
      out += line;
    } else {
      for (float v : {m.px[i], m.py[i], m.pz[i]}) Put(&out, v, big);
    }
  }
  for (size_t t = 0; t < m.TriangleCount(); ++t) {
    if (ascii) {
      std::snprintf(line, sizeof line, "3 %u %u %u\n", m.i0[t], m.i1[t], m.i2[t]);
      out += line;
    } else {
      Put(&out, uint8_t(3), big);
      for (uint32_t i : {m.i0[t], m.i1[t], m.i2[t]}) Put(&out, int32_t(i), big);
    }
  }
  return out;
}

std::string SerializedBytes(const MeshSoA& m) {
  std::string raw;
  Put(&raw, uint32_t(0x1000), false);  // single precision, positions only
  raw += std::string("mesh") + '\0';
  Put(&raw, uint64_t(m.VertexCount()), false);
  Put(&raw, uint64_t(m.TriangleCount()), false);
  for (size_t i = 0; i < m.VertexCount(); ++i)
    for (float v : {m.px[i], m.py[i], m.pz[i]}) Put(&raw, v, false);
  for (size_t t = 0; t < m.TriangleCount(); ++t)
    for (uint32_t i : {m.i0[t], m.i1[t], m.i2[t]}) Put(&raw, i, false);
  uLongf size = compressBound(uLong(raw.size()));
  std::string out;
  Put(&out, uint16_t(0x041C), false);
  Put(&out, uint16_t(4), false);
  std::string compressed(size, '\0');
  compress(reinterpret_cast<Bytef*>(compressed.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
           uLong(raw.size()));
  compressed.resize(size);
  out += compressed;
  Put(&out, uint64_t(0), false);
  Put(&out, uint32_t(1), false);
  return out;
}

bool SameTriangles(const MeshSoA& a, const MeshSoA& b) {
  if (a.VertexCount() != b.VertexCount() || a.TriangleCount() != b.TriangleCount()) return false;
  for (size_t i = 0; i < a.VertexCount(); ++i)
    if (a.px[i] != b.px[i] || a.py[i] != b.py[i] || a.pz[i] != b.pz[i]) return false;
  for (size_t t = 0; t < a.TriangleCount(); ++t)
    if (a.i0[t] != b.i0[t] || a.i1[t] != b.i1[t] || a.i2[t] != b.i2[t]) return false;
  return true;
}

}  // namespace

int RunMeshLoadTableMode(const std::vector<std::string>& args) {
  std::string mesh_path, out_dir = std::filesystem::temp_directory_path().string();
  int repeat = 5;
  bool keep = false;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--repeat" && i + 1 < args.size()) repeat = std::max(1, std::atoi(args[++i].c_str()));
    else if (args[i] == "--keep") keep = true;
    else if (args[i] == "--out-dir" && i + 1 < args.size()) out_dir = args[++i];
    else if (mesh_path.empty()) mesh_path = args[i];
    else {
      std::fprintf(stderr, "usage: lanes_bench --mesh-load-table MESH.obj [--repeat N] [--out-dir DIR] [--keep]\n");
      return 2;
    }
  }
  if (mesh_path.empty()) {
    std::fprintf(stderr, "usage: lanes_bench --mesh-load-table MESH.obj [--repeat N] [--out-dir DIR] [--keep]\n");
    return 2;
  }
  try {
    const MeshSoA source = LoadMeshFile(mesh_path);
    struct Row {
      std::string label, path;
    };
    std::vector<Row> rows = {{"obj", mesh_path}};
    const std::string stem = (std::filesystem::path(out_dir) / "lanes_mesh_load").string();
    for (const char* format : {"binary_little_endian", "binary_big_endian", "ascii"}) {
      const std::string path = stem + "_" + format + ".ply";
      std::ofstream(path, std::ios::binary) << PlyBytes(source, format);
      rows.push_back({std::string("ply ") + format, path});
    }
    std::ofstream(stem + ".serialized", std::ios::binary) << SerializedBytes(source);
    rows.push_back({"serialized", stem + ".serialized"});

    // Rounds over every format in turn, so that a busy machine slows them alike.
    std::vector<std::vector<double>> ms(rows.size());
    std::vector<bool> same(rows.size(), true);
    for (int r = 0; r < repeat; ++r) {
      for (size_t k = 0; k < rows.size(); ++k) {
        Timer timer;
        const MeshSoA m = LoadMeshFile(rows[k].path);
        ms[k].push_back(timer.Milliseconds());
        same[k] = same[k] && (k == 0 || SameTriangles(m, source));
      }
    }
    std::printf("%s: %zu triangles, %zu vertices; median of %d loads, formats taking turns\n", mesh_path.c_str(),
                source.TriangleCount(), source.VertexCount(), repeat);
    std::printf("%-26s %12s %10s %10s\n", "format", "bytes", "ms", "obj/this");
    double obj_ms = 0;
    bool all_same = true;
    for (size_t k = 0; k < rows.size(); ++k) {
      std::sort(ms[k].begin(), ms[k].end());
      const double median = ms[k][ms[k].size() / 2];
      if (k == 0) obj_ms = median;
      std::printf("%-26s %12ju %10.1f %9.2fx%s\n", rows[k].label.c_str(),
                  uintmax_t(std::filesystem::file_size(rows[k].path)), median, obj_ms / median,
                  same[k] ? "" : "  (DIFFERENT MESH)");
      all_same = all_same && same[k];
      if (k > 0 && !keep) std::filesystem::remove(rows[k].path);
    }
    if (!all_same) return 1;
  } catch (const Error& e) {
    std::fprintf(stderr, "lanes_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace lanes::bench
