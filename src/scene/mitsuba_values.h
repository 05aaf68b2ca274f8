#pragma once
// Typed attribute values of Mitsuba 3 scene elements (after $name substitution), and its
// <transform> operations. Private to the Mitsuba reader.

#include <functional>
#include <pugixml.hpp>
#include <string>

#include "core/transform.h"
#include "core/vec.h"
#include "scene/xml_positions.h"

namespace lanes {

/// Reads one element's attributes as numbers, vectors and colours, failing with the
/// attribute's file:line:column.
class AttributeReader {
 public:
  using Substitute = std::function<std::string(pugi::xml_attribute)>;
  AttributeReader(pugi::xml_node node, const XmlPositions& positions, Substitute substitute)
      : node_(node), positions_(positions), substitute_(std::move(substitute)) {}

  pugi::xml_node node() const { return node_; }
  const XmlPositions& positions() const { return positions_; }
  /// The same reader for another element of the same file.
  AttributeReader For(pugi::xml_node other) const { return AttributeReader(other, positions_, substitute_); }

  /// Whether the attribute is present.
  bool Has(const char* name) const { return bool(node_.attribute(name)); }
  /// The required attribute, substituted.
  std::string String(const char* name) const;
  bool Boolean(const char* name) const;
  int Integer(const char* name) const;
  float Float(const char* name) const;
  /// A float attribute, or `default_value` when absent.
  float Float(const char* name, float default_value) const;
  /// "value" as three numbers, or the x, y, z attributes (absent ones 0), as Mitsuba allows
  /// for points, vectors and translations.
  Vec3 Vector(float missing_component = 0) const;
  /// "value" as one number (a grey) or three.
  Vec3 Rgb() const;
  /// "value" as one number (a constant spectrum, which is that grey) or wavelength:value
  /// pairs reduced to linear sRGB (scene/spectrum_rgb.h). A spectrum file is refused.
  Vec3 Spectrum() const;

  /// Throws unless every attribute is one of `names`.
  void OnlyAttributes(std::initializer_list<const char*> names) const;

 private:
  [[noreturn]] void FailAt(const char* name, const std::string& message, size_t offset = 0) const;

  pugi::xml_node node_;
  const XmlPositions& positions_;
  Substitute substitute_;
};

/// The matrix of a Mitsuba <transform>: its operations (translate, rotate, scale, matrix,
/// lookat) in document order, each applied after the ones before it.
Matrix4 ReadMitsubaTransform(pugi::xml_node transform, const AttributeReader& owner);

}  // namespace lanes
