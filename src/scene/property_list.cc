#include "scene/property_list.h"

#include "core/log.h"

namespace lanes {
namespace {

// "a float", "an integer": the messages read as sentences.
std::string WithArticle(PropertyType type) {
  return type == PropertyType::kInteger ? std::string("an integer")
                                        : std::string("a ") + PropertyTypeName(type);
}

}  // namespace

const char* PropertyTypeName(PropertyType type) {
  switch (type) {
    case PropertyType::kBoolean:
      return "boolean";
    case PropertyType::kInteger:
      return "integer";
    case PropertyType::kFloat:
      return "float";
    case PropertyType::kString:
      return "string";
    case PropertyType::kPoint:
      return "point";
    case PropertyType::kVector:
      return "vector";
    case PropertyType::kColor:
      return "color";
    case PropertyType::kTransform:
      return "transform";
  }
  return "unknown";
}

void PropertyList::Set(const std::string& name, PropertyType type, Value value,
                       const SourceLocation& where) {
  auto it = index_.find(name);
  if (it != index_.end()) {
    Warn(where.ToString() + ": property '" + name + "' given twice; the last value is used");
    Entry& entry = entries_[it->second];
    entry.type = type;
    entry.value = std::move(value);
    entry.location = where;
    entry.read = false;  // The new value has not been read yet.
    return;
  }
  index_.emplace(name, entries_.size());
  entries_.push_back(Entry{name, type, std::move(value), where, false});
}

void PropertyList::SetBoolean(const std::string& name, bool value, const SourceLocation& where) {
  Set(name, PropertyType::kBoolean, value, where);
}
void PropertyList::SetInteger(const std::string& name, int value, const SourceLocation& where) {
  Set(name, PropertyType::kInteger, value, where);
}
void PropertyList::SetFloat(const std::string& name, float value, const SourceLocation& where) {
  Set(name, PropertyType::kFloat, value, where);
}
void PropertyList::SetString(const std::string& name, const std::string& value,
                             const SourceLocation& where) {
  Set(name, PropertyType::kString, value, where);
}
void PropertyList::SetPoint(const std::string& name, Vec3 value, const SourceLocation& where) {
  Set(name, PropertyType::kPoint, value, where);
}
void PropertyList::SetVector(const std::string& name, Vec3 value, const SourceLocation& where) {
  Set(name, PropertyType::kVector, value, where);
}
void PropertyList::SetColor(const std::string& name, Vec3 value, const SourceLocation& where) {
  Set(name, PropertyType::kColor, value, where);
}
void PropertyList::SetTransform(const std::string& name, const Matrix4& value,
                                const SourceLocation& where) {
  Set(name, PropertyType::kTransform, value, where);
}

const PropertyList::Entry* PropertyList::Find(const std::string& name) const {
  auto it = index_.find(name);
  return it == index_.end() ? nullptr : &entries_[it->second];
}

const PropertyList::Entry* PropertyList::FindTyped(const std::string& name,
                                                   PropertyType type) const {
  const Entry* entry = Find(name);
  if (entry == nullptr) return nullptr;
  const bool is_number = entry->type == PropertyType::kFloat || entry->type == PropertyType::kInteger;
  bool convertible = entry->type == type ||
                     (type == PropertyType::kFloat && entry->type == PropertyType::kInteger) ||
                     (type == PropertyType::kColor && numbers_are_grey_ && is_number);
  if (!convertible)
    throw Error(entry->location, "property '" + name + "' is " + WithArticle(entry->type) +
                                     ", expected " + WithArticle(type));
  entry->read = true;
  return entry;
}

const PropertyList::Entry& PropertyList::FindRequired(const std::string& name,
                                                      PropertyType type) const {
  const Entry* entry = FindTyped(name, type);
  if (entry == nullptr) {
    std::string message =
        "missing required property '" + name + "' (" + PropertyTypeName(type) + ")";
    if (!object_description_.empty()) message += " on " + object_description_;
    throw Error(object_location_, message);
  }
  return *entry;
}

bool PropertyList::GetBoolean(const std::string& name) const {
  return std::get<bool>(FindRequired(name, PropertyType::kBoolean).value);
}
bool PropertyList::GetBoolean(const std::string& name, bool default_value) const {
  const Entry* e = FindTyped(name, PropertyType::kBoolean);
  return e ? std::get<bool>(e->value) : default_value;
}

int PropertyList::GetInteger(const std::string& name) const {
  return std::get<int>(FindRequired(name, PropertyType::kInteger).value);
}
int PropertyList::GetInteger(const std::string& name, int default_value) const {
  const Entry* e = FindTyped(name, PropertyType::kInteger);
  return e ? std::get<int>(e->value) : default_value;
}

namespace {
float AsFloat(const std::variant<bool, int, float, std::string, Vec3, Matrix4>& v) {
  if (const int* i = std::get_if<int>(&v)) return static_cast<float>(*i);
  return std::get<float>(v);
}
}  // namespace

float PropertyList::GetFloat(const std::string& name) const {
  return AsFloat(FindRequired(name, PropertyType::kFloat).value);
}
float PropertyList::GetFloat(const std::string& name, float default_value) const {
  const Entry* e = FindTyped(name, PropertyType::kFloat);
  return e ? AsFloat(e->value) : default_value;
}

std::string PropertyList::GetString(const std::string& name) const {
  return std::get<std::string>(FindRequired(name, PropertyType::kString).value);
}
std::string PropertyList::GetString(const std::string& name,
                                    const std::string& default_value) const {
  const Entry* e = FindTyped(name, PropertyType::kString);
  return e ? std::get<std::string>(e->value) : default_value;
}

Vec3 PropertyList::GetPoint(const std::string& name) const {
  return std::get<Vec3>(FindRequired(name, PropertyType::kPoint).value);
}
Vec3 PropertyList::GetPoint(const std::string& name, Vec3 default_value) const {
  const Entry* e = FindTyped(name, PropertyType::kPoint);
  return e ? std::get<Vec3>(e->value) : default_value;
}

Vec3 PropertyList::GetVector(const std::string& name) const {
  return std::get<Vec3>(FindRequired(name, PropertyType::kVector).value);
}
Vec3 PropertyList::GetVector(const std::string& name, Vec3 default_value) const {
  const Entry* e = FindTyped(name, PropertyType::kVector);
  return e ? std::get<Vec3>(e->value) : default_value;
}

namespace {
Vec3 AsColor(const std::variant<bool, int, float, std::string, Vec3, Matrix4>& v) {
  if (const Vec3* c = std::get_if<Vec3>(&v)) return *c;
  return Vec3(AsFloat(v));  // a grey, where numbers_are_grey allowed it
}
}  // namespace

Vec3 PropertyList::GetColor(const std::string& name) const {
  return AsColor(FindRequired(name, PropertyType::kColor).value);
}
Vec3 PropertyList::GetColor(const std::string& name, Vec3 default_value) const {
  const Entry* e = FindTyped(name, PropertyType::kColor);
  return e ? AsColor(e->value) : default_value;
}

Matrix4 PropertyList::GetTransform(const std::string& name) const {
  return std::get<Matrix4>(FindRequired(name, PropertyType::kTransform).value);
}
Matrix4 PropertyList::GetTransform(const std::string& name, const Matrix4& default_value) const {
  const Entry* e = FindTyped(name, PropertyType::kTransform);
  return e ? std::get<Matrix4>(e->value) : default_value;
}

bool PropertyList::Has(const std::string& name) const {
  const Entry* e = Find(name);
  if (e == nullptr) return false;
  e->read = true;
  return true;
}

PropertyType PropertyList::TypeOf(const std::string& name) const {
  const Entry* e = Find(name);
  if (e == nullptr) throw Error(object_location_, "no property named '" + name + "'");
  return e->type;
}

const SourceLocation& PropertyList::LocationOf(const std::string& name) const {
  const Entry* e = Find(name);
  if (e == nullptr) throw Error(object_location_, "no property named '" + name + "'");
  return e->location;
}

std::vector<std::string> PropertyList::UnreadNames() const {
  std::vector<std::string> names;
  for (const Entry& e : entries_)
    if (!e.read) names.push_back(e.name);
  return names;
}

std::vector<std::string> PropertyList::Names() const {
  std::vector<std::string> names;
  names.reserve(entries_.size());
  for (const Entry& e : entries_) names.push_back(e.name);
  return names;
}

bool PropertyList::CopyFrom(const PropertyList& other, const std::string& name, const std::string& new_name) {
  const Entry* entry = other.Find(name);
  if (!entry) return false;
  entry->read = true;
  Set(new_name, entry->type, entry->value, entry->location);
  return true;
}

}  // namespace lanes
