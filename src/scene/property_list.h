#pragma once
// The named, typed parameters of one scene object, as read from its property elements.
// Objects pull their parameters out by name; the list remembers which ones were read so that
// the scene assembler can warn about parameters nobody used (usually a misspelt name).

#include <string>
#include <unordered_map>
#include <variant>
#include <vector>

#include "core/error.h"
#include "core/transform.h"
#include "core/vec.h"

namespace lanes {

/// The property element kinds of the Nori format, one per XML tag.
enum class PropertyType {
  kBoolean,
  kInteger,
  kFloat,
  kString,
  kPoint,
  kVector,
  kColor,
  kTransform
};

/// The XML tag of a property type: "boolean", "integer", ..., "transform".
const char* PropertyTypeName(PropertyType type);

/// Named parameters of one object. Setting a name twice warns and keeps the last value.
///
/// Getters come in two forms: `GetX(name)` means the property is required and throws an Error
/// at the object's location when it is absent; `GetX(name, default_value)` returns the default
/// when absent. Both throw an Error at the property's location when it exists with another type,
/// except that GetFloat also accepts an integer property: `<integer name="fov" value="40"/>` can
/// only mean 40.0, and refusing it would make users learn a distinction with no benefit. No other
/// conversions are made (a point is not a vector, a color is not a point).
class PropertyList {
 public:
  /// Setters used by the reader; `where` is the location of the property element.
  void SetBoolean(const std::string& name, bool value, const SourceLocation& where);
  void SetInteger(const std::string& name, int value, const SourceLocation& where);
  void SetFloat(const std::string& name, float value, const SourceLocation& where);
  void SetString(const std::string& name, const std::string& value, const SourceLocation& where);
  void SetPoint(const std::string& name, Vec3 value, const SourceLocation& where);
  void SetVector(const std::string& name, Vec3 value, const SourceLocation& where);
  void SetColor(const std::string& name, Vec3 value, const SourceLocation& where);
  void SetTransform(const std::string& name, const Matrix4& value, const SourceLocation& where);

  /// Required boolean; throws if absent or not a boolean.
  bool GetBoolean(const std::string& name) const;
  /// Boolean, or `default_value` if absent; throws if present with another type.
  bool GetBoolean(const std::string& name, bool default_value) const;
  /// Required integer.
  int GetInteger(const std::string& name) const;
  /// Integer, or `default_value` if absent.
  int GetInteger(const std::string& name, int default_value) const;
  /// Required float; an integer property is accepted and converted.
  float GetFloat(const std::string& name) const;
  /// Float (or integer, converted), or `default_value` if absent.
  float GetFloat(const std::string& name, float default_value) const;
  /// Required string.
  std::string GetString(const std::string& name) const;
  /// String, or `default_value` if absent.
  std::string GetString(const std::string& name, const std::string& default_value) const;
  /// Required point.
  Vec3 GetPoint(const std::string& name) const;
  /// Point, or `default_value` if absent.
  Vec3 GetPoint(const std::string& name, Vec3 default_value) const;
  /// Required vector.
  Vec3 GetVector(const std::string& name) const;
  /// Vector, or `default_value` if absent.
  Vec3 GetVector(const std::string& name, Vec3 default_value) const;
  /// Required color.
  Vec3 GetColor(const std::string& name) const;
  /// Color, or `default_value` if absent.
  Vec3 GetColor(const std::string& name, Vec3 default_value) const;
  /// Required transform.
  Matrix4 GetTransform(const std::string& name) const;
  /// Transform, or `default_value` if absent.
  Matrix4 GetTransform(const std::string& name, const Matrix4& default_value) const;

  /// Copies property `name` of `other`, if it has one, under `new_name` (same type, value and
  /// location) and counts it as read there; returns whether it existed. How Mitsuba's
  /// parameters reach loaders written for Nori's names.
  bool CopyFrom(const PropertyList& other, const std::string& name, const std::string& new_name);

  /// Whether a property of that name exists (any type). Counts as reading it.
  bool Has(const std::string& name) const;
  /// The type of an existing property; throws if absent. Does not count as reading it.
  PropertyType TypeOf(const std::string& name) const;
  /// Location of the property's element; throws if absent. Does not count as reading it.
  const SourceLocation& LocationOf(const std::string& name) const;

  /// Where the owning object's element starts; used for "missing required property" errors.
  void set_object_location(const SourceLocation& where) { object_location_ = where; }
  const SourceLocation& object_location() const { return object_location_; }
  /// A short description of the owning object, e.g. `<mesh type="obj">`, added to messages
  /// about missing properties so that they say which object is incomplete. Optional.
  void set_object_description(const std::string& description) { object_description_ = description; }
  const std::string& object_description() const { return object_description_; }

  /// Whether GetColor accepts a float or integer property as that grey: Mitsuba 3 lets a number
  /// stand for any colour parameter, Nori does not.
  void set_numbers_are_grey(bool value) { numbers_are_grey_ = value; }
  bool numbers_are_grey() const { return numbers_are_grey_; }

  /// Names never read by any Get*/Has since they were (last) set, in the order first set.
  std::vector<std::string> UnreadNames() const;
  /// All property names, in the order first set.
  std::vector<std::string> Names() const;
  /// Number of properties.
  size_t size() const { return entries_.size(); }
  /// Whether there are no properties.
  bool empty() const { return entries_.empty(); }

 private:
  using Value = std::variant<bool, int, float, std::string, Vec3, Matrix4>;
  struct Entry {
    std::string name;
    PropertyType type;
    Value value;
    SourceLocation location;
    // Mutable because reading is logically const; the flag only feeds UnreadNames().
    mutable bool read = false;
  };

  void Set(const std::string& name, PropertyType type, Value value, const SourceLocation& where);
  /// The entry, or nullptr when absent.
  const Entry* Find(const std::string& name) const;
  /// The entry, which must have `type` (or be convertible to it); marks it read. Throws when
  /// the entry has another type. Returns nullptr when absent.
  const Entry* FindTyped(const std::string& name, PropertyType type) const;
  /// Like FindTyped, but a missing property is an error.
  const Entry& FindRequired(const std::string& name, PropertyType type) const;

  std::vector<Entry> entries_;
  std::unordered_map<std::string, size_t> index_;
  SourceLocation object_location_;
  std::string object_description_;
  bool numbers_are_grey_ = false;
};

}  // namespace lanes
