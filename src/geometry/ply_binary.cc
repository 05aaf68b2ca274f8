// The binary PLY body: one pass per element over the mapped bytes. Fixed-size vertex records
// are converted in parallel; faces and strips, whose records vary in size, in one sequential
// pass each.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "core/error.h"
#include "geometry/ply_body.h"

namespace lanes::ply {
namespace {

template <bool kSwap, typename U>
U LoadBits(const char* p) {
  U u;
  std::memcpy(&u, p, sizeof u);
  if constexpr (kSwap) {
    if constexpr (sizeof(U) == 2) u = U(__builtin_bswap16(u));
    else if constexpr (sizeof(U) == 4) u = U(__builtin_bswap32(u));
    else if constexpr (sizeof(U) == 8) u = U(__builtin_bswap64(u));
  }
  return u;
}

template <bool kSwap, typename T, typename U>
T LoadAs(const char* p) {
  const U u = LoadBits<kSwap, U>(p);
  T t;
  std::memcpy(&t, &u, sizeof t);
  return t;
}

template <bool kSwap>
double ReadNumber(const char* p, PlyType type) {
  switch (type) {
    case PlyType::kInt8: return double(int8_t(*p));
    case PlyType::kUint8: return double(uint8_t(*p));
    case PlyType::kInt16: return double(LoadAs<kSwap, int16_t, uint16_t>(p));
    case PlyType::kUint16: return double(LoadBits<kSwap, uint16_t>(p));
    case PlyType::kInt32: return double(LoadAs<kSwap, int32_t, uint32_t>(p));
    case PlyType::kUint32: return double(LoadBits<kSwap, uint32_t>(p));
    case PlyType::kFloat32: return double(LoadAs<kSwap, float, uint32_t>(p));
    case PlyType::kFloat64: return LoadAs<kSwap, double, uint64_t>(p);
  }
  return 0;
}

/// Integer types only (the header reader checks that counts and indices are integers).
template <bool kSwap>
int64_t ReadInteger(const char* p, PlyType type) {
  switch (type) {
    case PlyType::kInt8: return int8_t(*p);
    case PlyType::kUint8: return uint8_t(*p);
    case PlyType::kInt16: return LoadAs<kSwap, int16_t, uint16_t>(p);
    case PlyType::kUint16: return LoadBits<kSwap, uint16_t>(p);
    case PlyType::kInt32: return LoadAs<kSwap, int32_t, uint32_t>(p);
    case PlyType::kUint32: return LoadBits<kSwap, uint32_t>(p);
    default: return 0;
  }
}

template <bool kSwap>
class BinaryReader {
 public:
  BinaryReader(std::string_view data, const MeshLayout& layout, const std::string& path, MeshSoA* mesh)
      : data_(data), layout_(layout), where_{path}, mesh_(mesh),
        triangles_(mesh, layout.vertex->count) {}

  void Element(const PlyElement& e) {
    if (&e == layout_.vertex) Vertices(e);
    else if (&e == layout_.face) Polygons(e, layout_.face_indices, false);
    else if (&e == layout_.strips) Polygons(e, layout_.strip_indices, true);
    else Skip(e);
  }

  void End() const {
    if (pos_ != data_.size())
      throw Error(where_, std::to_string(data_.size() - pos_) +
                              " bytes follow the last element (do the header's element counts match the data?)");
  }

 private:
  /// Bytes left, or throws for a record that runs past the end.
  void Need(uint64_t bytes, const PlyElement& e, uint64_t record) const {
    if (bytes > data_.size() - pos_)
      throw Error(where_, "truncated file: " + RecordName(e, record) + " runs past the end of the data");
  }

  /// The size of the variable record at pos_, checked against the data.
  size_t RecordSize(const PlyElement& e, uint64_t record) const {
    uint64_t size = 0;
    for (const PlyProperty& p : e.properties) {
      if (!p.is_list) {
        size += PlyTypeSize(p.type);
        continue;
      }
      const size_t count_bytes = PlyTypeSize(p.count_type);
      Need(size + count_bytes, e, record);
      const int64_t n = ReadInteger<kSwap>(data_.data() + pos_ + size, p.count_type);
      if (n < 0) throw Error(where_, RecordName(e, record) + ": list '" + p.name + "' has a negative length");
      size += count_bytes + uint64_t(n) * PlyTypeSize(p.type);
    }
    Need(size, e, record);
    return size_t(size);
  }

  void Skip(const PlyElement& e) {
    if (e.FixedSize()) {
      const uint64_t bytes = SaturatingBytes(e.count, e.RecordBytes());
      Need(bytes, e, std::min(e.count - 1, (data_.size() - pos_) / std::max<size_t>(1, e.RecordBytes())));
      pos_ += size_t(bytes);
      return;
    }
    for (uint64_t r = 0; r < e.count; ++r) pos_ += RecordSize(e, r);
  }

  static uint64_t SaturatingBytes(uint64_t count, uint64_t size) {
    uint64_t r;
    return __builtin_mul_overflow(count, size, &r) ? std::numeric_limits<uint64_t>::max() : r;
  }

  /// Offsets of every property in the record at `record_start` (lists: of their count).
  void Offsets(const PlyElement& e, size_t record_start, std::vector<size_t>* offsets) const {
    offsets->clear();
    size_t at = record_start;
    for (const PlyProperty& p : e.properties) {
      offsets->push_back(at);
      if (p.is_list)
        at += PlyTypeSize(p.count_type) + size_t(ReadInteger<kSwap>(data_.data() + at, p.count_type)) * PlyTypeSize(p.type);
      else at += PlyTypeSize(p.type);
    }
  }

  /// Converts vertex `i` from the properties at `offsets`; returns the name of the first
  /// value that is not a finite float, or nullptr.
  const char* Vertex(const PlyElement& e, size_t i, const size_t* offsets) const {
    MeshSoA& m = *mesh_;
    const char* bad = nullptr;
    auto get = [&](int property) {
      const double d = ReadNumber<kSwap>(data_.data() + offsets[property], e.properties[size_t(property)].type);
      const float f = float(d);
      if (!std::isfinite(f) && !bad) bad = e.properties[size_t(property)].name.c_str();
      return f;
    };
    m.px[i] = get(layout_.x); m.py[i] = get(layout_.y); m.pz[i] = get(layout_.z);
    if (layout_.HasNormals()) { m.nx[i] = get(layout_.nx); m.ny[i] = get(layout_.ny); m.nz[i] = get(layout_.nz); }
    if (layout_.HasUvs()) { m.u[i] = get(layout_.u); m.v[i] = get(layout_.v); }
    if (const char* attribute = StoreAttributes(e, i, offsets, layout_.vertex_attributes); attribute && !bad)
      bad = attribute;
    return bad;
  }

  /// Element `index`'s attribute values from the properties at `offsets`; returns the name of
  /// the first that is not a finite float, or nullptr.
  const char* StoreAttributes(const PlyElement& e, size_t index, const size_t* offsets,
                              const std::vector<AttributeSource>& sources) const {
    const char* bad = nullptr;
    for (const AttributeSource& s : sources) {
      const PlyProperty& p = e.properties[size_t(s.property)];
      const float value = AttributeValue(ReadNumber<kSwap>(data_.data() + offsets[s.property], p.type), p.type);
      if (!std::isfinite(value) && !bad) bad = p.name.c_str();
      MeshAttribute& a = mesh_->attributes[s.attribute];
      a.values[index * a.channels + s.channel] = value;
    }
    return bad;
  }

  void BadVertex(const PlyElement& e, uint64_t i, const char* property) const {
    throw Error(where_, RecordName(e, i) + ": '" + property + "' is not a finite single-precision number");
  }

  void Vertices(const PlyElement& e) {
    if (!e.FixedSize()) {  // rare: a list among the vertex properties
      std::vector<size_t> offsets;
      for (uint64_t i = 0; i < e.count; ++i) {
        const size_t size = RecordSize(e, i);
        Offsets(e, pos_, &offsets);
        if (const char* bad = Vertex(e, size_t(i), offsets.data())) BadVertex(e, i, bad);
        pos_ += size;
      }
      return;
    }
    const size_t stride = e.RecordBytes();
    Need(SaturatingBytes(e.count, stride), e, e.count ? (data_.size() - pos_) / std::max<size_t>(1, stride) : 0);
    std::vector<size_t> relative;
    Offsets(e, 0, &relative);
    const size_t base = pos_;
    std::atomic<uint64_t> first_bad{std::numeric_limits<uint64_t>::max()};
    tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(e.count), 8192), [&](const tbb::blocked_range<size_t>& r) {
      std::vector<size_t> offsets(relative.size());
      for (size_t i = r.begin(); i < r.end(); ++i) {
        for (size_t k = 0; k < relative.size(); ++k) offsets[k] = base + i * stride + relative[k];
        if (Vertex(e, i, offsets.data())) {
          uint64_t seen = first_bad.load();
          while (i < seen && !first_bad.compare_exchange_weak(seen, i)) {}
          return;
        }
      }
    });
    if (const uint64_t i = first_bad.load(); i != std::numeric_limits<uint64_t>::max()) {
      std::vector<size_t> offsets(relative.size());
      for (size_t k = 0; k < relative.size(); ++k) offsets[k] = base + size_t(i) * stride + relative[k];
      BadVertex(e, i, Vertex(e, size_t(i), offsets.data()));
    }
    pos_ += size_t(e.count) * stride;
  }

  void Polygons(const PlyElement& e, int list, bool strips) {
    std::vector<int64_t> corners;
    const char* d = data_.data();
    const bool faces = &e == layout_.face && !layout_.face_attributes.empty();
    std::vector<size_t> offsets(e.properties.size());
    for (uint64_t r = 0; r < e.count; ++r) {
      const size_t first_triangle = mesh_->i0.size();
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        offsets[k] = pos_;
        if (!p.is_list) {
          Need(PlyTypeSize(p.type), e, r);
          pos_ += PlyTypeSize(p.type);
          continue;
        }
        const size_t count_bytes = PlyTypeSize(p.count_type), value_bytes = PlyTypeSize(p.type);
        Need(count_bytes, e, r);
        const int64_t n = ReadInteger<kSwap>(d + pos_, p.count_type);
        pos_ += count_bytes;
        if (n < 0) throw Error(where_, RecordName(e, r) + ": list '" + p.name + "' has a negative length");
        Need(uint64_t(n) * value_bytes, e, r);
        if (int(k) == list) {
          corners.resize(size_t(n));
          for (int64_t c = 0; c < n; ++c) corners[size_t(c)] = ReadInteger<kSwap>(d + pos_ + size_t(c) * value_bytes, p.type);
          if (strips) triangles_.Strip(corners.data(), uint64_t(n), where_, e, r);
          else triangles_.Face(corners.data(), uint64_t(n), where_, e, r);
        }
        pos_ += size_t(n) * value_bytes;
      }
      if (!faces) continue;
      // Every triangle of the polygon gets the face's values.
      for (MeshAttribute& a : mesh_->attributes)
        if (a.per_face) a.values.resize(mesh_->i0.size() * a.channels);
      for (size_t t = first_triangle; t < mesh_->i0.size(); ++t)
        if (const char* bad = StoreAttributes(e, t, offsets.data(), layout_.face_attributes))
          throw Error(where_, RecordName(e, r) + ": '" + bad + "' is not a finite single-precision number");
    }
  }

  std::string_view data_;
  const MeshLayout& layout_;
  SourceLocation where_;
  MeshSoA* mesh_;
  TriangleAssembler triangles_;
  size_t pos_ = 0;
};

template <bool kSwap>
void ReadBody(std::string_view data, const PlyHeader& header, const MeshLayout& layout, const std::string& path,
              MeshSoA* mesh) {
  BinaryReader<kSwap> reader(data, layout, path, mesh);
  for (const PlyElement& e : header.elements) reader.Element(e);
  reader.End();
}

}  // namespace

void ReadBinaryBody(std::string_view data, const PlyHeader& header, const MeshLayout& layout,
                    const std::string& path, MeshSoA* mesh) {
  const bool big = header.format == PlyFormat::kBinaryBigEndian;
  if (big == (std::endian::native == std::endian::big)) ReadBody<false>(data, header, layout, path, mesh);
  else ReadBody<true>(data, header, layout, path, mesh);
}

}  // namespace lanes::ply
