#include "scene/mitsuba_values.h"

#include <cmath>
#include <vector>

#include "core/error.h"
#include "scene/spectrum_rgb.h"
#include "scene/value_parsing.h"

namespace lanes {
namespace {

// Below this sine of the angle between lookat's up and view direction, the frame is decided by
// rounding noise rather than by the file.
constexpr double kMinLookAtSine = 1e-6;

std::string Tag(pugi::xml_node node) { return "<" + std::string(node.name()) + ">"; }

}  // namespace

void AttributeReader::FailAt(const char* name, const std::string& message, size_t offset) const {
  pugi::xml_attribute attr = node_.attribute(name);
  throw Error(attr ? positions_.AtValue(attr, node_, offset) : positions_.At(node_), message);
}

void AttributeReader::OnlyAttributes(std::initializer_list<const char*> names) const {
  for (pugi::xml_attribute attr : node_.attributes()) {
    bool known = false;
    std::string list;
    for (const char* n : names) {
      known = known || std::string_view(attr.name()) == n;
      list += std::string(list.empty() ? "" : ", ") + n;
    }
    if (!known)
      throw Error(positions_.AtName(attr, node_), "unexpected attribute '" + std::string(attr.name()) + "' on " +
                                                      Tag(node_) + "; expected " + list);
  }
}

std::string AttributeReader::String(const char* name) const {
  pugi::xml_attribute attr = node_.attribute(name);
  if (!attr) throw Error(positions_.At(node_), "missing attribute '" + std::string(name) + "' on " + Tag(node_));
  return substitute_(attr);
}

bool AttributeReader::Boolean(const char* name) const {
  bool b = false;
  ValueError error;
  if (!ParseBooleanValue(String(name), &b, &error)) FailAt(name, "invalid " + Tag(node_) + " value: " + error.message);
  return b;
}

int AttributeReader::Integer(const char* name) const {
  int i = 0;
  ValueError error;
  if (!ParseIntegerValue(String(name), &i, &error)) FailAt(name, "invalid " + Tag(node_) + " value: " + error.message);
  return i;
}

float AttributeReader::Float(const char* name) const {
  float f = 0;
  ValueError error;
  if (!ParseFloatValue(String(name), &f, &error))
    FailAt(name, "invalid '" + std::string(name) + "' of " + Tag(node_) + ": " + error.message);
  return f;
}

float AttributeReader::Float(const char* name, float default_value) const {
  return Has(name) ? Float(name) : default_value;
}

Vec3 AttributeReader::Vector(float missing_component) const {
  if (Has("value")) {
    if (Has("x") || Has("y") || Has("z"))
      throw Error(positions_.At(node_), Tag(node_) + " takes either value or x, y, z, not both");
    const std::string text = String("value");
    Vec3 v;
    ValueError error;
    if (!ParseVec3Value(text, &v, &error)) FailAt("value", "invalid " + Tag(node_) + " value: " + error.message, error.offset);
    return v;
  }
  if (!Has("x") && !Has("y") && !Has("z"))
    throw Error(positions_.At(node_), Tag(node_) + " needs value=\"x, y, z\" or x, y, z attributes");
  return Vec3(Float("x", missing_component), Float("y", missing_component), Float("z", missing_component));
}

Vec3 AttributeReader::Rgb() const {
  OnlyAttributes({"name", "value"});
  const std::string text = String("value");
  const std::vector<ValueToken> tokens = SplitValueList(text);
  float v[3];
  ValueError error;
  if (tokens.size() == 1) {
    if (!ParseFloatValue(text, &v[0], &error)) FailAt("value", "invalid " + Tag(node_) + " value: " + error.message);
    return Vec3(v[0]);
  }
  if (!ParseFloatList(text, v, &error))
    FailAt("value", "invalid " + Tag(node_) + " value: " + error.message + " (one number, or three: r, g, b)",
           error.offset);
  return Vec3(v[0], v[1], v[2]);
}

Vec3 AttributeReader::Spectrum() const {
  OnlyAttributes({"name", "value", "filename"});
  if (Has("filename"))
    FailAt("filename", "spectrum files are not supported; give the spectrum as value=\"wavelength:value, ...\"");
  const std::string text = String("value");
  const std::vector<ValueToken> tokens = SplitValueList(text);
  ValueError error;
  if (tokens.size() == 1 && tokens[0].text.find(':') == std::string_view::npos) {
    float v = 0;
    if (!ParseFloatValue(text, &v, &error)) FailAt("value", "invalid <spectrum> value: " + error.message);
    return Vec3(v);
  }
  std::vector<SpectrumSample> samples;
  for (const ValueToken& token : tokens) {
    const size_t colon = token.text.find(':');
    float wavelength = 0, value = 0;
    if (colon == std::string_view::npos || !ParseFloatToken(token.text.substr(0, colon), &wavelength, &error) ||
        !ParseFloatToken(token.text.substr(colon + 1), &value, &error))
      FailAt("value", "invalid <spectrum> value: '" + std::string(token.text) +
                          "' is not wavelength:value (nanometres, then the value)", token.offset);
    if (!samples.empty() && !(wavelength > samples.back().wavelength_nm))
      FailAt("value", "<spectrum> wavelengths must increase", token.offset);
    samples.push_back({wavelength, value});
  }
  if (samples.empty()) FailAt("value", "<spectrum> has no value");
  return SpectrumToLinearSrgb(samples);
}

namespace {

Matrix4 ReadOperation(const AttributeReader& op) {
  const std::string_view tag = op.node().name();
  for (pugi::xml_node child : op.node().children())
    if (child.type() == pugi::node_element)
      throw Error(op.positions().At(child), "<" + std::string(tag) + "> takes only attributes");
  if (tag == "translate") {
    op.OnlyAttributes({"value", "x", "y", "z"});
    return TranslateMatrix(op.Vector(0));
  }
  if (tag == "scale") {
    op.OnlyAttributes({"value", "x", "y", "z"});
    // One number scales uniformly; x, y, z leave the absent axes alone.
    if (op.Has("value") && SplitValueList(op.String("value")).size() == 1) return ScaleMatrix(Vec3(op.Float("value")));
    return ScaleMatrix(op.Vector(1));
  }
  if (tag == "rotate") {
    op.OnlyAttributes({"angle", "axis", "value", "x", "y", "z"});
    const float angle = op.Float("angle");
    Vec3 axis;
    if (op.Has("axis")) {
      ValueError error;
      if (!ParseVec3Value(op.String("axis"), &axis, &error))
        throw Error(op.positions().AtValue(op.node().attribute("axis"), op.node()), "invalid rotation axis: " + error.message);
    } else {
      axis = op.Vector(0);
    }
    if (axis.x == 0 && axis.y == 0 && axis.z == 0)
      throw Error(op.positions().At(op.node()), "the rotation axis is zero; it needs a direction");
    return RotateMatrix(angle, axis);
  }
  if (tag == "matrix") {
    op.OnlyAttributes({"value"});
    const std::string text = op.String("value");
    const size_t count = SplitValueList(text).size();
    if (count != 16 && count != 9)
      throw Error(op.positions().AtValue(op.node().attribute("value"), op.node()),
                  "<matrix> value has " + std::to_string(count) + " numbers; expected 16 (4x4) or 9 (3x3), row by row");
    float v[16];
    ValueError error;
    if (!ParseFloatList(text, std::span<float>(v, count), &error))
      throw Error(op.positions().AtValue(op.node().attribute("value"), op.node(), error.offset),
                  "invalid <matrix> value: " + error.message);
    Matrix4 m;
    if (count == 16) {
      for (int i = 0; i < 16; ++i) m.m[i] = v[i];
    } else {
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) m(r, c) = v[r * 3 + c];
    }
    return m;
  }
  if (tag == "lookat") {
    op.OnlyAttributes({"origin", "target", "up"});
    auto vec = [&](const char* name, Vec3 fallback) {
      if (!op.Has(name)) return fallback;
      Vec3 v;
      ValueError error;
      if (!ParseVec3Value(op.String(name), &v, &error))
        throw Error(op.positions().AtValue(op.node().attribute(name), op.node(), error.offset),
                    "invalid '" + std::string(name) + "' of <lookat>: " + error.message);
      return v;
    };
    if (!op.Has("origin") || !op.Has("target"))
      throw Error(op.positions().At(op.node()), "<lookat> needs origin and target");
    const Vec3 origin = vec("origin", Vec3(0)), target = vec("target", Vec3(0));
    const double d[3] = {double(target.x) - origin.x, double(target.y) - origin.y, double(target.z) - origin.z};
    const double dl = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (dl == 0) throw Error(op.positions().At(op.node()), "lookat target equals origin, so there is no view direction");
    // Without an up vector Mitsuba picks one perpendicular to the view direction; the least
    // aligned world axis is such a choice.
    Vec3 default_up(0, 1, 0);
    if (std::abs(d[1]) / dl > 0.9) default_up = Vec3(0, 0, 1);
    const Vec3 up = vec("up", default_up);
    const double c[3] = {up.y * d[2] - up.z * d[1], up.z * d[0] - up.x * d[2], up.x * d[1] - up.y * d[0]};
    const double ul = std::sqrt(double(up.x) * up.x + double(up.y) * up.y + double(up.z) * up.z);
    const double sine = ul > 0 ? std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) / (ul * dl) : 0;
    Matrix4 m;
    if (!(sine >= kMinLookAtSine) || !LookAtMatrix(origin, target, up, &m))
      throw Error(op.positions().At(op.node()),
                  "lookat up vector is zero or parallel to the view direction, so the camera's roll is undefined");
    return m;
  }
  throw Error(op.positions().At(op.node()), "unexpected element <" + std::string(tag) +
                                                "> inside <transform>; expected translate, rotate, scale, matrix or lookat");
}

}  // namespace

Matrix4 ReadMitsubaTransform(pugi::xml_node transform, const AttributeReader& owner) {
  Matrix4 m;
  for (pugi::xml_node child : transform.children()) {
    if (child.type() != pugi::node_element) continue;
    m = ReadOperation(owner.For(child)) * m;
  }
  return m;
}

}  // namespace lanes
