// The ascii PLY body: whitespace-separated numbers, records in header order. Errors name the
// line of the offending number.

#include <charconv>
#include <cmath>
#include <limits>
#include <vector>

#include "core/error.h"
#include "geometry/ply_body.h"

namespace lanes::ply {
namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

/// The range of an integer type, for counts and indices that do not fit theirs.
void IntegerRange(PlyType type, int64_t* lo, int64_t* hi) {
  switch (type) {
    case PlyType::kInt8: *lo = -128; *hi = 127; return;
    case PlyType::kUint8: *lo = 0; *hi = 255; return;
    case PlyType::kInt16: *lo = -32768; *hi = 32767; return;
    case PlyType::kUint16: *lo = 0; *hi = 65535; return;
    case PlyType::kInt32: *lo = std::numeric_limits<int32_t>::min(); *hi = std::numeric_limits<int32_t>::max(); return;
    default: *lo = 0; *hi = std::numeric_limits<uint32_t>::max(); return;
  }
}

class AsciiReader {
 public:
  AsciiReader(std::string_view data, int first_line, const MeshLayout& layout, const std::string& path,
              MeshSoA* mesh)
      : data_(data), line_(first_line), last_token_line_(first_line), layout_(layout), path_(path), mesh_(mesh),
        triangles_(mesh, layout.vertex->count) {}

  void Element(const PlyElement& e) {
    if (&e == layout_.vertex) Vertices(e);
    else if (&e == layout_.face) Polygons(e, layout_.face_indices, false);
    else if (&e == layout_.strips) Polygons(e, layout_.strip_indices, true);
    else Polygons(e, -1, false);
  }

  void End() {
    SkipSpace();
    if (pos_ < data_.size())
      throw Error(Here(), "more data after the last element (do the header's element counts match the data?)");
  }

 private:
  SourceLocation Here() const { return {path_, line_}; }

  void SkipSpace() {
    while (pos_ < data_.size() && IsSpace(data_[pos_])) line_ += data_[pos_++] == '\n';
  }

  std::string_view Token(const PlyElement& e, uint64_t record) {
    SkipSpace();
    if (pos_ >= data_.size())  // at the line of the last number read, not past the end
      throw Error(SourceLocation{path_, last_token_line_}, "truncated file: " + RecordName(e, record) + " is incomplete");
    const size_t start = pos_;
    last_token_line_ = line_;
    while (pos_ < data_.size() && !IsSpace(data_[pos_])) ++pos_;
    return data_.substr(start, pos_ - start);
  }

  int64_t Integer(const PlyElement& e, uint64_t record, const PlyProperty& p, PlyType type) {
    const std::string_view t = Token(e, record);
    int64_t value = 0;
    const char* first = t.data() + (t[0] == '+');
    auto [end, ec] = std::from_chars(first, t.data() + t.size(), value);
    int64_t lo, hi;
    IntegerRange(type, &lo, &hi);
    if (ec != std::errc() || end != t.data() + t.size() || value < lo || value > hi)
      throw Error(Here(), RecordName(e, record) + ": '" + p.name + "' expects an integer of its type, got '" +
                              std::string(t) + "'");
    return value;
  }

  double Real(const PlyElement& e, uint64_t record, const PlyProperty& p) {
    if (PlyTypeIsInteger(p.type)) return double(Integer(e, record, p, p.type));
    const std::string_view t = Token(e, record);
    double value = 0;
    const char* first = t.data() + (t[0] == '+');
    auto [end, ec] = std::from_chars(first, t.data() + t.size(), value);
    if (ec != std::errc() || end != t.data() + t.size())
      throw Error(Here(), RecordName(e, record) + ": '" + p.name + "' expects a number, got '" + std::string(t) + "'");
    return value;
  }

  void Vertices(const PlyElement& e) {
    MeshSoA& m = *mesh_;
    std::vector<float> values(e.properties.size());
    std::vector<double> raw(e.properties.size());
    for (uint64_t r = 0; r < e.count; ++r) {
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (p.is_list) {
          SkipList(e, r, p);
          continue;
        }
        const double d = Real(e, r, p);
        raw[k] = d;
        values[k] = float(d);
        const int ik = int(k);
        const bool used = ik == layout_.x || ik == layout_.y || ik == layout_.z ||
                          (layout_.HasNormals() && (ik == layout_.nx || ik == layout_.ny || ik == layout_.nz)) ||
                          (layout_.HasUvs() && (ik == layout_.u || ik == layout_.v));
        if (used && !std::isfinite(values[k]))
          throw Error(Here(), RecordName(e, r) + ": '" + p.name + "' is not a finite single-precision number");
      }
      const size_t i = size_t(r);
      m.px[i] = values[size_t(layout_.x)]; m.py[i] = values[size_t(layout_.y)]; m.pz[i] = values[size_t(layout_.z)];
      if (layout_.HasNormals()) {
        m.nx[i] = values[size_t(layout_.nx)]; m.ny[i] = values[size_t(layout_.ny)]; m.nz[i] = values[size_t(layout_.nz)];
      }
      if (layout_.HasUvs()) { m.u[i] = values[size_t(layout_.u)]; m.v[i] = values[size_t(layout_.v)]; }
      StoreAttributes(e, r, layout_.vertex_attributes, raw, i);
    }
  }

  /// Element `index`'s attribute values from the record's raw numbers.
  void StoreAttributes(const PlyElement& e, uint64_t r, const std::vector<AttributeSource>& sources,
                       const std::vector<double>& raw, size_t index) {
    for (const AttributeSource& s : sources) {
      const PlyProperty& p = e.properties[size_t(s.property)];
      const float value = AttributeValue(raw[size_t(s.property)], p.type);
      if (!std::isfinite(value))
        throw Error(Here(), RecordName(e, r) + ": '" + p.name + "' is not a finite single-precision number");
      MeshAttribute& a = mesh_->attributes[s.attribute];
      a.values[index * a.channels + s.channel] = value;
    }
  }

  void SkipList(const PlyElement& e, uint64_t r, const PlyProperty& p) {
    const int64_t n = Integer(e, r, p, p.count_type);
    if (n < 0) throw Error(Here(), RecordName(e, r) + ": list '" + p.name + "' has a negative length");
    for (int64_t c = 0; c < n; ++c) Real(e, r, p);
  }

  /// Faces, strips (list >= 0 is their index list) and elements the mesh does not use.
  void Polygons(const PlyElement& e, int list, bool strips) {
    std::vector<int64_t> corners;
    std::vector<double> raw(e.properties.size());
    const bool faces = &e == layout_.face && !layout_.face_attributes.empty();
    for (uint64_t r = 0; r < e.count; ++r) {
      const size_t first_triangle = mesh_->i0.size();
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (int(k) != list) {
          if (p.is_list) SkipList(e, r, p);
          else raw[k] = Real(e, r, p);
          continue;
        }
        const int64_t n = Integer(e, r, p, p.count_type);
        if (n < 0) throw Error(Here(), RecordName(e, r) + ": list '" + p.name + "' has a negative length");
        const int line = line_;  // a face's problems are reported at the line it starts on
        corners.clear();
        for (int64_t c = 0; c < n; ++c) corners.push_back(Integer(e, r, p, p.type));
        const SourceLocation where{path_, line};
        if (strips) triangles_.Strip(corners.data(), uint64_t(n), where, e, r);
        else triangles_.Face(corners.data(), uint64_t(n), where, e, r);
      }
      if (!faces) continue;
      // Every triangle of the polygon gets the face's values.
      for (MeshAttribute& a : mesh_->attributes)
        if (a.per_face) a.values.resize(mesh_->i0.size() * a.channels);
      for (size_t t = first_triangle; t < mesh_->i0.size(); ++t) StoreAttributes(e, r, layout_.face_attributes, raw, t);
    }
  }

  std::string_view data_;
  size_t pos_ = 0;
  int line_;
  int last_token_line_ = 0;
  const MeshLayout& layout_;
  const std::string& path_;
  MeshSoA* mesh_;
  TriangleAssembler triangles_;
};

}  // namespace

void ReadAsciiBody(std::string_view data, const PlyHeader& header, const MeshLayout& layout,
                   const std::string& path, MeshSoA* mesh) {
  AsciiReader reader(data, header.body_line, layout, path, mesh);
  for (const PlyElement& e : header.elements) reader.Element(e);
  reader.End();
}

}  // namespace lanes::ply
