#include "geometry/serialized_reader.h"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "core/error.h"
#include "core/input_recorder.h"
#include "core/mapped_file.h"
#include "core/memory_budget.h"
#include "geometry/mesh_finish.h"

namespace lanes {
namespace {

// The format, as Mitsuba 3's serialized plugin documents it: little endian throughout.
constexpr uint16_t kMagic = 0x041C;
constexpr uint32_t kHasNormals = 0x0001, kHasUvs = 0x0002, kHasColors = 0x0008, kFaceNormals = 0x0010,
                   kDoublePrecision = 0x2000;
constexpr uint64_t kMaxSerializedBytes = uint64_t(16) << 30;
// DEFLATE cannot expand by more than about this factor, so counts claiming more are corrupt.
constexpr uint64_t kMaxInflateRatio = 1032;

template <typename T>
T LoadLittle(const char* p) {
  static_assert(std::endian::native == std::endian::little, "lanes reads .serialized on little-endian hosts");
  T t;
  std::memcpy(&t, p, sizeof t);
  return t;
}

/// Reads the decompressed stream of one shape in order.
class Inflater {
 public:
  Inflater(std::string_view compressed, const SourceLocation& where) : where_(where) {
    if (compressed.size() > std::numeric_limits<uInt>::max())
      throw Error(where_, "shapes over 4 GiB compressed are not supported");
    stream_.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
    stream_.avail_in = uInt(compressed.size());
    if (inflateInit(&stream_) != Z_OK) throw Error(where_, "cannot start zlib decompression");
  }
  ~Inflater() { inflateEnd(&stream_); }
  Inflater(const Inflater&) = delete;
  Inflater& operator=(const Inflater&) = delete;

  /// Fills dst with the next n bytes, or throws for a stream that ends first or is corrupt.
  void Read(void* dst, size_t n, const char* what) {
    stream_.next_out = static_cast<Bytef*>(dst);
    while (n > 0) {
      const uInt step = uInt(std::min<size_t>(n, size_t(1) << 30));
      stream_.avail_out = step;
      const int rc = inflate(&stream_, Z_NO_FLUSH);
      n -= step - stream_.avail_out;
      if (rc == Z_OK) continue;  // progress; a call that can make none says Z_BUF_ERROR
      if (n == 0) break;
      if (rc == Z_STREAM_END || rc == Z_BUF_ERROR)
        throw Error(where_, std::string("truncated: the compressed data ends inside the ") + what);
      throw Error(where_, std::string("corrupt zlib stream in the ") + what + " (" + Message(rc) + ")");
    }
  }

  /// Throws unless the stream ends here.
  void ExpectEnd() {
    char extra;
    stream_.next_out = reinterpret_cast<Bytef*>(&extra);
    stream_.avail_out = 1;
    const int rc = inflate(&stream_, Z_FINISH);
    if (stream_.avail_out == 0)
      throw Error(where_, "the shape holds more data than its vertex and triangle counts describe");
    if (rc == Z_DATA_ERROR) throw Error(where_, "corrupt zlib stream at its end (" + Message(rc) + ")");
    if (rc != Z_STREAM_END) throw Error(where_, "truncated: the compressed stream has no end");
  }

 private:
  std::string Message(int rc) const { return stream_.msg ? stream_.msg : "zlib error " + std::to_string(rc); }

  z_stream stream_{};
  SourceLocation where_;
};

/// Reads `count` records of `dims` reals (float or double) into the arrays of `out`,
/// through a bounded buffer; throws at the first non-finite value.
void ReadReals(Inflater& in, uint64_t count, bool doubles, std::initializer_list<HugePageVector<float>*> out,
               const char* what, const SourceLocation& where) {
  const size_t dims = out.size(), real = doubles ? 8 : 4, record = dims * real;
  const size_t batch = size_t(std::clamp<uint64_t>(count, 1, (size_t(1) << 20) / record));
  std::vector<char> buffer(batch * record);
  std::vector<HugePageVector<float>*> arrays(out);
  for (auto* a : arrays) a->resize(count);
  for (uint64_t first = 0; first < count; first += batch) {
    const size_t n = size_t(std::min<uint64_t>(batch, count - first));
    in.Read(buffer.data(), n * record, what);
    for (size_t i = 0; i < n; ++i) {
      for (size_t d = 0; d < dims; ++d) {
        const char* p = buffer.data() + i * record + d * real;
        const float f = doubles ? float(LoadLittle<double>(p)) : LoadLittle<float>(p);
        if (!std::isfinite(f))
          throw Error(where, std::string(what) + " of vertex " + std::to_string(first + i) +
                                 " is not a finite single-precision number");
        (*arrays[d])[size_t(first + i)] = f;
      }
    }
  }
}

/// The bytes of shape `index`: from its header to the next shape, or to the offset table.
std::string_view ShapeBytes(std::string_view data, uint16_t version, uint32_t index, const SourceLocation& where) {
  const size_t entry = version == 4 ? 8 : 4;
  bool table_ok = data.size() >= 8;
  uint64_t count = 0, table_start = 0;
  if (table_ok) {
    count = LoadLittle<uint32_t>(data.data() + data.size() - 4);
    const uint64_t table_bytes = SaturatingAdd(SaturatingMul(count, entry), 4);
    table_ok = count > 0 && table_bytes <= data.size() - 4;
    table_start = data.size() - table_bytes;
  }
  auto offset = [&](uint64_t i) {
    const char* p = data.data() + table_start + i * entry;
    return entry == 8 ? LoadLittle<uint64_t>(p) : uint64_t(LoadLittle<uint32_t>(p));
  };
  if (table_ok) {
    for (uint64_t i = 0; i < count && table_ok; ++i)
      table_ok = SaturatingAdd(offset(i), 4) <= table_start && (i == 0 ? offset(0) == 0 : offset(i) > offset(i - 1));
  }
  if (!table_ok) {
    // Mitsuba reads the first shape without consulting the table; a file without one (or
    // with a broken one) is readable there and nowhere else.
    if (index == 0) return data;
    throw Error(where, "the shape offset table at the end of the file is missing or corrupt");
  }
  if (index >= count)
    throw Error(where, "shape_index " + std::to_string(index) + " is out of range (the file has " +
                           std::to_string(count) + " shape" + (count == 1 ? "" : "s") + ")");
  const uint64_t begin = offset(index), end = index + 1 < count ? offset(index + 1) : table_start;
  return data.substr(size_t(begin), size_t(end - begin));
}

}  // namespace

MeshSoA LoadSerialized(const std::string& path, uint32_t shape_index, const Transform& to_world) {
  const MappedFile file(path, kMaxSerializedBytes, "mesh file");
  InputRecorder::RecordBytes(file.text());  // for the scene's input hash, when one is taken
  return LoadSerializedBytes(file.text(), path, shape_index, to_world);
}

MeshSoA LoadSerializedBytes(std::string_view data, const std::string& path, uint32_t shape_index,
                            const Transform& to_world) {
  const SourceLocation file{path};
  if (data.size() < 4 || LoadLittle<uint16_t>(data.data()) != kMagic)
    throw Error(file, "not a Mitsuba .serialized file (bad magic number)");
  const uint16_t version = LoadLittle<uint16_t>(data.data() + 2);
  if (version != 3 && version != 4)
    throw Error(file, "unsupported .serialized format version " + std::to_string(version) + " (lanes reads 3 and 4)");
  const std::string_view shape = ShapeBytes(data, version, shape_index, file);
  const SourceLocation where{path + " (shape " + std::to_string(shape_index) + ")"};
  if (shape.size() < 4 || LoadLittle<uint16_t>(shape.data()) != kMagic ||
      LoadLittle<uint16_t>(shape.data() + 2) != version)
    throw Error(where, "the shape does not start with the file's magic number and version");

  Inflater in(shape.substr(4), where);
  uint32_t flags = 0;
  in.Read(&flags, 4, "shape header");
  if (version == 4) {  // a NUL-terminated name, which lanes does not use
    for (char c = 1; c != 0;) in.Read(&c, 1, "shape name");
  }
  uint64_t counts[2];
  in.Read(counts, 16, "shape header");
  const uint64_t vertices = counts[0], triangles = counts[1];
  if (vertices > std::numeric_limits<uint32_t>::max() || triangles > std::numeric_limits<uint32_t>::max())
    throw Error(where, "too many vertices or triangles for 32-bit indices (" + std::to_string(vertices) +
                           " vertices, " + std::to_string(triangles) + " triangles)");
  const bool doubles = flags & kDoublePrecision;
  const uint64_t reals = 3 + (flags & kHasNormals ? 3 : 0) + (flags & kHasUvs ? 2 : 0) + (flags & kHasColors ? 3 : 0);
  const uint64_t payload = vertices * reals * (doubles ? 8 : 4) + triangles * 12;
  if (payload > SaturatingMul(shape.size(), kMaxInflateRatio))
    throw Error(where, "the shape's counts (" + std::to_string(vertices) + " vertices, " + std::to_string(triangles) +
                           " triangles) need more data than its compressed bytes can hold");
  CheckFitsInMemory(vertices * 32 + triangles * 16,
                    "loading this mesh (" + std::to_string(vertices) + " vertices, " + std::to_string(triangles) +
                        " triangles)",
                    where);

  MeshSoA mesh;
  mesh.name = where.file;
  ReadReals(in, vertices, doubles, {&mesh.px, &mesh.py, &mesh.pz}, "position", where);
  if (flags & kHasNormals) ReadReals(in, vertices, doubles, {&mesh.nx, &mesh.ny, &mesh.nz}, "normal", where);
  if (flags & kHasUvs) ReadReals(in, vertices, doubles, {&mesh.u, &mesh.v}, "uv", where);
  if (flags & kHasColors) {
    HugePageVector<float> r, g, b;  // colours are not used; read to check and pass them
    ReadReals(in, vertices, doubles, {&r, &g, &b}, "colour", where);
  }
  for (auto* c : {&mesh.i0, &mesh.i1, &mesh.i2}) c->resize(size_t(triangles));
  std::vector<uint32_t> buffer(size_t(std::min<uint64_t>(triangles, 1 << 18)) * 3);
  for (uint64_t first = 0; first < triangles; first += buffer.size() / 3) {
    const size_t n = size_t(std::min<uint64_t>(buffer.size() / 3, triangles - first));
    in.Read(buffer.data(), n * 12, "triangle indices");
    for (size_t k = 0; k < 3 * n; ++k)
      if (buffer[k] >= vertices)
        throw Error(where, "triangle " + std::to_string(first + k / 3) + ": vertex index " +
                               std::to_string(buffer[k]) + " is out of range (the shape has " +
                               std::to_string(vertices) + " vertices)");
    for (size_t t = 0; t < n; ++t) {
      mesh.i0[size_t(first + t)] = buffer[3 * t];
      mesh.i1[size_t(first + t)] = buffer[3 * t + 1];
      mesh.i2[size_t(first + t)] = buffer[3 * t + 2];
    }
  }
  in.ExpectEnd();
  FinishMesh(to_world, &mesh);
  if (flags & kFaceNormals) ApplyMeshOptions(MeshOptions{.face_normals = true}, &mesh);
  return mesh;
}

}  // namespace lanes
