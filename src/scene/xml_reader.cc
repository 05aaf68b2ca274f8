#include "scene/xml_reader.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <pugixml.hpp>
#include <span>
#include <vector>

#include "core/input_recorder.h"
#include "core/log.h"
#include "core/transform.h"
#include "scene/value_parsing.h"
#include "scene/xml_positions.h"

namespace lanes {
namespace {

constexpr std::string_view kObjectTags[] = {"scene",  "mesh",       "bsdf",    "emitter",
                                            "camera", "integrator", "sampler", "rfilter",
                                            "test",   "medium",     "phase",   "texture"};
constexpr std::string_view kPropertyTags[] = {"boolean", "integer", "float", "string",
                                              "point",   "vector",  "color", "transform"};
constexpr std::string_view kTransformOps[] = {"translate", "scale", "rotate", "matrix", "lookat"};

// Real scenes nest four deep at most (test > scene > mesh > bsdf); the limit only keeps a
// pathological file from overflowing the stack in the recursive descent.
constexpr int kMaxObjectDepth = 64;

// Below this sine of the angle between lookat's up and view direction, the frame is decided by
// rounding noise rather than by the file; no deliberate camera is within 0.00006 degrees of it.
constexpr double kMinLookAtSine = 1e-6;

bool Contains(std::span<const std::string_view> names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// "a, b, c" or, with `last` = "or", "a, b or c".
std::string JoinNames(std::span<const std::string_view> names, const char* last = nullptr) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0)
      s += (last != nullptr && i + 1 == names.size()) ? std::string(" ") + last + " " : ", ";
    s += names[i];
  }
  return s;
}

std::string Tag(std::string_view name) { return "<" + std::string(name) + ">"; }

class Reader {
 public:
  Reader(std::string_view text, const std::string& path)
      : text_(text), path_(path), positions_(text, &buffer_, path) {
    std::string dir = std::filesystem::path(path).parent_path().string();
    base_directory_ = dir.empty() ? "." : dir;
  }

  std::unique_ptr<SceneNode> Read() {
    if (text_.size() > kMaxSceneFileBytes)
      Fail(SourceLocation{path_}, "scene text is " + std::to_string(text_.size()) +
                                      " bytes; scene files over 256 MiB are refused");
    if (size_t nul = text_.find('\0'); nul != std::string_view::npos)
      Fail(At(nul),
           "the file contains a NUL byte; a scene file is XML text (is this a binary file?)");
    if (TrimWhitespace(text_).empty())
      Fail(SourceLocation{path_}, "the scene file is empty; expected a <scene> or <test> element");

    // Parsing in place keeps every name and value pointing at its original offset in the
    // buffer, which is how attributes (which pugixml gives no offset for) get a location.
    buffer_.assign(text_.begin(), text_.end());
    pugi::xml_parse_result result = doc_.load_buffer_inplace(
        buffer_.data(), buffer_.size(), pugi::parse_default, pugi::encoding_utf8);
    if (result.status == pugi::status_no_document_element)
      Fail(SourceLocation{path_}, "no root element; expected a <scene> or <test> element");
    if (!result) {
      size_t offset = static_cast<size_t>(std::max<ptrdiff_t>(result.offset, 0));
      std::string message = std::string("malformed XML: ") + result.description();
      if (result.status == pugi::status_end_element_mismatch) {
        bool at_closing_tag = offset >= 2 && text_.substr(offset - 2, 2) == "</";
        message += at_closing_tag ? " (this closing tag does not match the element left open)"
                                  : " (the file ends before every element is closed)";
        // For a truncated file pugixml points somewhere near the last tag; the end of the
        // file is where the missing closing tags belong.
        if (!at_closing_tag) offset = text_.size();
      }
      Fail(At(offset), message);
    }

    pugi::xml_node root;
    for (pugi::xml_node child : doc_.children()) {
      if (child.type() != pugi::node_element) continue;
      if (root)
        Fail(At(child), "a second root element " + Tag(child.name()) +
                            "; a scene file holds exactly one <scene> or <test>");
      root = child;
    }
    if (!root) Fail(SourceLocation{path_}, "no root element; expected a <scene> or <test> element");
    std::string_view root_tag = root.name();
    if (root_tag != "scene" && root_tag != "test")
      Fail(At(root), "the root element must be <scene> or <test>, found " + Tag(root_tag));
    return ReadObject(root, 1);
  }

 private:
  [[noreturn]] static void Fail(const SourceLocation& where, const std::string& message) {
    throw Error(where, message);
  }

  SourceLocation At(size_t offset) const { return positions_.At(offset); }
  SourceLocation At(pugi::xml_node node) const { return positions_.At(node); }
  SourceLocation AtName(pugi::xml_attribute attr, pugi::xml_node owner) const {
    return positions_.AtName(attr, owner);
  }
  SourceLocation AtValue(pugi::xml_attribute attr, pugi::xml_node owner,
                         size_t offset_in_value = 0) const {
    return positions_.AtValue(attr, owner, offset_in_value);
  }

  // Checks that `node` has each of `expected` once and nothing else; `required` says whether
  // they must all be present.
  void CheckAttributes(pugi::xml_node node, std::initializer_list<std::string_view> expected,
                       bool required = true) const {
    std::span<const std::string_view> names(expected.begin(), expected.size());
    std::vector<std::string_view> seen;
    for (pugi::xml_attribute attr : node.attributes()) {
      std::string_view name = attr.name();
      if (!Contains(names, name))
        Fail(AtName(attr, node), "unexpected attribute '" + std::string(name) + "' on " +
                                     Tag(node.name()) + "; expected " + JoinNames(names));
      if (Contains(seen, name))
        Fail(AtName(attr, node),
             "attribute '" + std::string(name) + "' given twice on " + Tag(node.name()));
      seen.push_back(name);
    }
    if (!required) return;
    for (std::string_view name : names)
      if (!Contains(seen, name))
        Fail(At(node), "missing attribute '" + std::string(name) + "' on " + Tag(node.name()) +
                           "; expected " + JoinNames(names));
  }

  // Text between elements means nothing in the format; it is skipped, but a warning catches
  // `<float name="x">2</float>`-style mistakes.
  void SkipText(pugi::xml_node text, pugi::xml_node parent) const {
    std::string_view content = TrimWhitespace(text.value());
    if (content.empty()) return;
    std::string shown(content.substr(0, 40));
    if (content.size() > 40) shown += "...";
    Warn(At(text).ToString() + ": ignoring text '" + shown + "' inside " + Tag(parent.name()) +
         " (values go in attributes)");
  }

  void NoElementChildren(pugi::xml_node node, const char* why) const {
    for (pugi::xml_node child : node.children()) {
      if (child.type() == pugi::node_element)
        Fail(At(child), Tag(node.name()) + " cannot contain elements, found " + Tag(child.name()) +
                            "; " + why);
      if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata)
        SkipText(child, node);
    }
  }

  std::unique_ptr<SceneNode> ReadObject(pugi::xml_node node, int depth) {
    if (depth > kMaxObjectDepth)
      Fail(At(node), "objects nested more than " + std::to_string(kMaxObjectDepth) + " deep");
    auto object = std::make_unique<SceneNode>();
    object->tag = node.name();
    object->location = At(node);
    object->base_directory = base_directory_;

    bool is_scene = object->tag == "scene";
    if (object->tag == "texture") {
      // lanes' extension: a texture says which parameter of its parent it feeds (Mitsuba's
      // spelling, <texture type="bitmap" name="albedo">); the name is optional, the type not.
      CheckAttributes(node, {"type", "name"}, /*required=*/false);
      if (!node.attribute("type"))
        Fail(At(node), "missing attribute 'type' on <texture>; expected type (and optionally name)");
      object->name = node.attribute("name").value();
    } else {
      CheckAttributes(node, {"type"}, /*required=*/!is_scene);
    }
    pugi::xml_attribute type_attr = node.attribute("type");
    object->type = is_scene && !type_attr ? "scene" : type_attr.value();
    if (is_scene && object->type != "scene")
      Fail(AtValue(type_attr, node),
           "<scene> has type '" + object->type +
               "'; its only type is 'scene' (the attribute may be left out)");
    if (TrimWhitespace(object->type).empty())
      Fail(AtValue(type_attr, node), "empty type on " + Tag(object->tag) +
                                         "; expected the name of a " + object->tag + " type");
    object->properties.set_object_location(object->location);
    object->properties.set_object_description(
        is_scene ? std::string("<scene>") : "<" + object->tag + " type=\"" + object->type + "\">");

    for (pugi::xml_node child : node.children()) {
      switch (child.type()) {
        case pugi::node_element:
          break;
        case pugi::node_pcdata:
        case pugi::node_cdata:
          SkipText(child, node);
          continue;
        default:
          continue;  // Comments, processing instructions, declarations.
      }
      std::string_view tag = child.name();
      if (Contains(kObjectTags, tag)) {
        object->children.push_back(ReadObject(child, depth + 1));
      } else if (Contains(kPropertyTags, tag)) {
        ReadProperty(child, &object->properties);
      } else if (Contains(kTransformOps, tag)) {
        Fail(At(child), Tag(tag) + " is a transform operation; it belongs inside <transform>");
      } else {
        Fail(At(child), "unknown element " + Tag(tag) + " inside " + Tag(object->tag) +
                            "; expected an object (" + JoinNames(kObjectTags) +
                            ") or a property (" + JoinNames(kPropertyTags) + ")");
      }
    }
    return object;
  }

  void ReadProperty(pugi::xml_node node, PropertyList* properties) {
    std::string_view tag = node.name();
    SourceLocation where = At(node);
    bool is_transform = tag == "transform";
    if (is_transform) {
      CheckAttributes(node, {"name"});
    } else {
      CheckAttributes(node, {"name", "value"});
      NoElementChildren(node, "a property's value goes in its value attribute");
    }
    pugi::xml_attribute name_attr = node.attribute("name");
    std::string name = name_attr.value();
    if (TrimWhitespace(name).empty())
      Fail(AtValue(name_attr, node), "empty property name on " + Tag(tag));

    if (is_transform) {
      properties->SetTransform(name, ReadTransform(node), where);
      return;
    }
    pugi::xml_attribute value_attr = node.attribute("value");
    std::string_view value = value_attr.value();
    ValueError error;
    auto fail = [&]() {
      Fail(AtValue(value_attr, node, error.offset),
           "invalid value of " + std::string(tag) + " property '" + name + "': " + error.message);
    };
    if (tag == "boolean") {
      bool b = false;
      if (!ParseBooleanValue(value, &b, &error)) fail();
      properties->SetBoolean(name, b, where);
    } else if (tag == "integer") {
      int i = 0;
      if (!ParseIntegerValue(value, &i, &error)) fail();
      properties->SetInteger(name, i, where);
    } else if (tag == "float") {
      float f = 0;
      if (!ParseFloatValue(value, &f, &error)) fail();
      properties->SetFloat(name, f, where);
    } else if (tag == "string") {
      properties->SetString(name, std::string(value), where);
    } else {
      Vec3 v;
      if (!ParseVec3Value(value, &v, &error)) fail();
      if (tag == "point") {
        properties->SetPoint(name, v, where);
      } else if (tag == "vector") {
        properties->SetVector(name, v, where);
      } else {
        properties->SetColor(name, v, where);
      }
    }
  }

  Matrix4 ReadTransform(pugi::xml_node node) {
    // Nori pre-multiplies each operation, so the first one listed is applied first.
    Matrix4 transform;
    for (pugi::xml_node child : node.children()) {
      switch (child.type()) {
        case pugi::node_element:
          break;
        case pugi::node_pcdata:
        case pugi::node_cdata:
          SkipText(child, node);
          continue;
        default:
          continue;
      }
      std::string_view tag = child.name();
      if (!Contains(kTransformOps, tag))
        Fail(At(child), "unexpected element " + Tag(tag) + " inside <transform>; expected " +
                            JoinNames(kTransformOps, "or"));
      transform = ReadTransformOp(child) * transform;
    }
    return transform;
  }

  float FloatAttribute(pugi::xml_node node, const char* name) const {
    pugi::xml_attribute attr = node.attribute(name);
    float f = 0;
    ValueError error;
    if (!ParseFloatValue(attr.value(), &f, &error))
      Fail(AtValue(attr, node, error.offset),
           "invalid '" + std::string(name) + "' of " + Tag(node.name()) + ": " + error.message);
    return f;
  }

  Vec3 Vec3Attribute(pugi::xml_node node, const char* name) const {
    pugi::xml_attribute attr = node.attribute(name);
    Vec3 v;
    ValueError error;
    if (!ParseVec3Value(attr.value(), &v, &error))
      Fail(AtValue(attr, node, error.offset),
           "invalid '" + std::string(name) + "' of " + Tag(node.name()) + ": " + error.message);
    return v;
  }

  Matrix4 ReadTransformOp(pugi::xml_node op) {
    std::string_view tag = op.name();
    NoElementChildren(op, "transform operations take only attributes");
    if (tag == "translate") {
      CheckAttributes(op, {"value"});
      return TranslateMatrix(Vec3Attribute(op, "value"));
    }
    if (tag == "scale") {
      CheckAttributes(op, {"value"});
      return ScaleMatrix(Vec3Attribute(op, "value"));
    }
    if (tag == "rotate") {
      CheckAttributes(op, {"angle", "axis"});
      float angle = FloatAttribute(op, "angle");
      Vec3 axis = Vec3Attribute(op, "axis");
      if (axis.x == 0 && axis.y == 0 && axis.z == 0)
        Fail(AtValue(op.attribute("axis"), op), "the rotation axis is zero; it needs a direction");
      return RotateMatrix(angle, axis);
    }
    if (tag == "matrix") {
      CheckAttributes(op, {"value"});
      pugi::xml_attribute attr = op.attribute("value");
      float v[16];
      ValueError error;
      if (!ParseFloatList(attr.value(), v, &error))
        Fail(AtValue(attr, op, error.offset),
             "invalid 'value' of <matrix>: " + error.message + " (a 4x4 matrix, row by row)");
      Matrix4 m;
      for (int i = 0; i < 16; ++i) m.m[i] = v[i];
      return m;
    }
    // lookat
    CheckAttributes(op, {"origin", "target", "up"});
    Vec3 origin = Vec3Attribute(op, "origin");
    Vec3 target = Vec3Attribute(op, "target");
    Vec3 up = Vec3Attribute(op, "up");
    double dir[3] = {double(target.x) - origin.x, double(target.y) - origin.y,
                     double(target.z) - origin.z};
    double dir_length = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    if (dir_length == 0)
      Fail(AtValue(op.attribute("target"), op),
           "lookat target equals origin, so there is no view direction");
    double u[3] = {up.x, up.y, up.z};
    double up_length = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (up_length == 0) Fail(AtValue(op.attribute("up"), op), "lookat up vector is zero");
    double c[3] = {u[1] * dir[2] - u[2] * dir[1], u[2] * dir[0] - u[0] * dir[2],
                   u[0] * dir[1] - u[1] * dir[0]};
    double sine = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) / (up_length * dir_length);
    Matrix4 m;
    if (!(sine >= kMinLookAtSine) || !LookAtMatrix(origin, target, up, &m))
      Fail(AtValue(op.attribute("up"), op),
           "lookat up vector is parallel to the view direction (target - origin), so the "
           "camera's roll is undefined");
    return m;
  }

  std::string_view text_;
  std::string path_;
  std::string base_directory_;
  std::vector<char> buffer_;
  XmlPositions positions_;
  pugi::xml_document doc_;
};

}  // namespace

bool IsObjectTag(std::string_view tag) { return Contains(kObjectTags, tag); }
bool IsPropertyTag(std::string_view tag) { return Contains(kPropertyTags, tag); }

std::unique_ptr<SceneNode> ParseSceneText(std::string_view text, const std::string& path,
                                          const SceneDefines& defines) {
  if (IsMitsubaSceneText(text)) return ParseMitsubaText(text, path, defines);
  if (!defines.empty())
    Warn(path + ": -D " + defines.front().first + " ignored: only Mitsuba 3 scenes take parameters");
  Reader reader(text, path);
  return reader.Read();
}

std::unique_ptr<SceneNode> ReadSceneFile(const std::string& path, const SceneDefines& defines) {
  const std::string text = ReadSceneFileText(path);
  return ParseSceneText(text, path, defines);
}

std::string ReadSceneFileText(const std::string& path) {
  namespace fs = std::filesystem;
  SourceLocation file{path};
  std::error_code ec;
  fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status))
    throw Error(file, "cannot read scene file: " +
                          (ec ? ec.message() : std::string("no such file or directory")));
  if (fs::is_directory(status)) throw Error(file, "is a directory, not a scene file");
  if (!fs::is_regular_file(status)) throw Error(file, "is not a regular file");
  std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw Error(file, "cannot read scene file: " + ec.message());
  if (size > kMaxSceneFileBytes)
    throw Error(file, "scene file is " + std::to_string(size) +
                          " bytes; scene files over 256 MiB are refused (is it a mesh?)");

  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(file, "cannot open scene file: " + std::string(std::strerror(errno)));
  std::string text(static_cast<size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (in.bad()) throw Error(file, "error while reading scene file");
  text.resize(static_cast<size_t>(in.gcount()));
  InputRecorder::RecordBytes(text);  // for the scene's input hash, when one is taken
  return text;
}

}  // namespace lanes
