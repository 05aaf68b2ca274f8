#include "scene/mitsuba_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <pugixml.hpp>
#include <span>

#include "core/log.h"
#include "scene/mitsuba_values.h"
#include "scene/xml_positions.h"
#include "scene/xml_reader.h"

namespace lanes {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kObjectTags[] = {"scene",   "shape",      "bsdf",    "emitter",
                                            "sensor",  "film",       "rfilter", "sampler",
                                            "integrator", "texture", "medium",  "phase",
                                            "volume"};
constexpr std::string_view kPropertyTags[] = {"boolean", "integer", "float", "string", "point",
                                              "vector",  "rgb",     "color", "spectrum",
                                              "transform"};

// Real scenes nest a handful deep; the limits keep a pathological file from overflowing the
// stack (objects) or an include chain from running away.
constexpr int kMaxObjectDepth = 64;
constexpr int kMaxIncludeDepth = 32;

bool IsOneOf(std::span<const std::string_view> names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string Tag(std::string_view name) { return "<" + std::string(name) + ">"; }

std::unique_ptr<SceneNode> Clone(const SceneNode& node) {
  auto copy = std::make_unique<SceneNode>();
  copy->tag = node.tag;
  copy->type = node.type;
  copy->name = node.name;
  copy->id = node.id;
  copy->dialect = node.dialect;
  copy->location = node.location;
  copy->properties = node.properties;
  copy->base_directory = node.base_directory;
  for (const auto& child : node.children) copy->children.push_back(Clone(*child));
  return copy;
}

// What every file of one load shares: parameters, declared ids, search paths, the include
// chain.
struct LoadContext {
  std::map<std::string, std::string> parameters;  // -D values and <default>s
  std::map<std::string, bool> from_command_line;
  std::map<std::string, const SceneNode*> objects;  // by id (and alias)
  std::vector<std::string> search_paths;
  std::vector<std::string> include_chain;  // canonical paths of the files being read
};

// One file being read: its text, the in-place parse buffer and document, and locations.
class FileReader {
 public:
  FileReader(std::string_view text, const std::string& path, LoadContext* context)
      : text_(text), path_(path), positions_(text, &buffer_, path), context_(context) {
    const std::string dir = fs::path(path).parent_path().string();
    directory_ = dir.empty() ? "." : dir;
  }

  // Parses the file and returns its root <scene>.
  pugi::xml_node Root() {
    if (size_t nul = text_.find('\0'); nul != std::string_view::npos)
      Fail(positions_.At(nul), "the file contains a NUL byte; a scene file is XML text");
    buffer_.assign(text_.begin(), text_.end());
    pugi::xml_parse_result result = doc_.load_buffer_inplace(buffer_.data(), buffer_.size(),
                                                             pugi::parse_default, pugi::encoding_utf8);
    if (!result) {
      const size_t offset = size_t(std::max<ptrdiff_t>(result.offset, 0));
      Fail(positions_.At(offset), std::string("malformed XML: ") + result.description());
    }
    pugi::xml_node root = doc_.document_element();
    if (!root || std::string_view(root.name()) != "scene")
      Fail(root ? positions_.At(root) : SourceLocation{path_},
           "a Mitsuba 3 scene file's root element must be <scene version=\"3.x\">");
    pugi::xml_attribute version = root.attribute("version");
    if (!version) Fail(positions_.At(root), "<scene> has no version attribute; Mitsuba 3 scenes need one");
    const std::string v = version.value();
    const int major = std::atoi(v.c_str());
    if (v.empty() || !std::isdigit(static_cast<unsigned char>(v[0])))
      Fail(positions_.AtValue(version, root), "version '" + v + "' is not a version number (e.g. 3.0.0)");
    if (major < 2 || major > 3)
      Fail(positions_.AtValue(version, root),
           "scene format version " + v + " is not supported: lanes reads Mitsuba 3 scenes (versions 2.x and "
           "3.x, which share one syntax); upgrade older files with Mitsuba 3's upgrade tool");
    return root;
  }

  // Reads the object element `node` (its attributes, properties and children).
  std::unique_ptr<SceneNode> ReadObject(pugi::xml_node node, int depth) {
    if (depth > kMaxObjectDepth)
      Fail(positions_.At(node), "objects nested more than " + std::to_string(kMaxObjectDepth) + " deep");
    auto object = std::make_unique<SceneNode>();
    object->tag = node.name();
    object->dialect = SceneDialect::kMitsuba3;
    object->location = positions_.At(node);
    object->base_directory = directory_;
    const bool is_scene = object->tag == "scene";
    for (pugi::xml_attribute attr : node.attributes()) {
      const std::string_view name = attr.name();
      if (name == "type") {
        object->type = Substituted(attr, node);
      } else if (name == "id") {
        object->id = Substituted(attr, node);
      } else if (name == "name") {
        object->name = Substituted(attr, node);
      } else if (!(is_scene && name == "version")) {
        Fail(positions_.AtName(attr, node), "unexpected attribute '" + std::string(name) + "' on " +
                                                Tag(object->tag) + "; expected type, id or name");
      }
    }
    if (is_scene) {
      if (!object->type.empty() && object->type != "scene")
        Fail(object->location, "<scene> takes no type");
      object->type = "scene";
    } else if (object->type.empty()) {
      Fail(object->location, "missing attribute 'type' on " + Tag(object->tag));
    }
    object->properties.set_object_location(object->location);
    object->properties.set_numbers_are_grey(true);
    object->properties.set_object_description(
        is_scene ? std::string("<scene>") : "<" + object->tag + " type=\"" + object->type + "\">");
    ReadContent(node, object.get(), depth);
    if (!object->id.empty()) Declare(object->id, object.get(), object->location);
    return object;
  }

  // Reads the children of `node` into `object` (also used for an included file's <scene>).
  void ReadContent(pugi::xml_node node, SceneNode* object, int depth) {
    for (pugi::xml_node child : node.children()) {
      if (child.type() != pugi::node_element) continue;  // text, comments, declarations
      const std::string_view tag = child.name();
      if (IsOneOf(kObjectTags, tag)) {
        if (tag == "scene") Fail(positions_.At(child), "<scene> cannot be nested");
        object->children.push_back(ReadObject(child, depth + 1));
      } else if (IsOneOf(kPropertyTags, tag)) {
        ReadProperty(child, &object->properties);
      } else if (tag == "ref") {
        object->children.push_back(ReadRef(child));
      } else if (tag == "default") {
        ReadDefault(child);
      } else if (tag == "include") {
        ReadInclude(child, object, depth);
      } else if (tag == "path") {
        CheckAttributes(child, {"value"});
        fs::path dir = Substituted(child.attribute("value"), child);
        if (dir.is_relative()) dir = fs::path(directory_) / dir;
        context_->search_paths.push_back(dir.lexically_normal().string());
      } else if (tag == "alias") {
        CheckAttributes(child, {"id", "as"});
        const std::string id = Substituted(child.attribute("id"), child);
        auto it = context_->objects.find(id);
        if (it == context_->objects.end())
          Fail(positions_.AtValue(child.attribute("id"), child), "<alias> of unknown id '" + id + "'");
        Declare(Substituted(child.attribute("as"), child), it->second, positions_.At(child));
      } else {
        Fail(positions_.At(child), "unknown element " + Tag(tag) + " inside " + Tag(object->tag) +
                                       " (Mitsuba 3's scene format has objects such as <shape>, <bsdf>, "
                                       "<emitter>, <sensor>, properties such as <float>, <rgb>, and "
                                       "<ref>, <include>, <default>, <path>, <alias>)");
      }
    }
  }

 private:
  [[noreturn]] static void Fail(const SourceLocation& where, const std::string& message) {
    throw Error(where, message);
  }

  void CheckAttributes(pugi::xml_node node, std::initializer_list<std::string_view> expected) const {
    std::span<const std::string_view> names(expected.begin(), expected.size());
    for (pugi::xml_attribute attr : node.attributes())
      if (!IsOneOf(names, attr.name()))
        Fail(positions_.AtName(attr, node),
             "unexpected attribute '" + std::string(attr.name()) + "' on " + Tag(node.name()));
    for (std::string_view name : names)
      if (!node.attribute(std::string(name).c_str()))
        Fail(positions_.At(node), "missing attribute '" + std::string(name) + "' on " + Tag(node.name()));
  }

  // The attribute's value with every $name replaced by its parameter's value.
  std::string Substituted(pugi::xml_attribute attr, pugi::xml_node owner) const {
    const std::string_view value = attr.value();
    std::string out;
    for (size_t i = 0; i < value.size(); ++i) {
      if (value[i] != '$') {
        out += value[i];
        continue;
      }
      size_t end = i + 1;
      while (end < value.size() && (std::isalnum(static_cast<unsigned char>(value[end])) || value[end] == '_'))
        ++end;
      const std::string name(value.substr(i + 1, end - i - 1));
      auto it = context_->parameters.find(name);
      if (name.empty() || it == context_->parameters.end())
        Fail(positions_.AtValue(attr, owner, i),
             "unknown parameter '$" + name + "' (define it with <default name=\"" + name +
                 "\" value=\"...\"/> or on the command line with -D " + name + "=...)");
      out += it->second;
      i = end - 1;
    }
    return out;
  }

  void Declare(const std::string& id, const SceneNode* object, const SourceLocation& where) {
    auto [it, inserted] = context_->objects.emplace(id, object);
    if (!inserted)
      Fail(where, "id '" + id + "' is already used by the object at " + it->second->location.ToString());
  }

  std::unique_ptr<SceneNode> ReadRef(pugi::xml_node node) {
    for (pugi::xml_attribute attr : node.attributes())
      if (std::string_view(attr.name()) != "id" && std::string_view(attr.name()) != "name")
        Fail(positions_.AtName(attr, node), "unexpected attribute '" + std::string(attr.name()) +
                                                "' on <ref>; expected id and optionally name");
    if (!node.attribute("id")) Fail(positions_.At(node), "missing attribute 'id' on <ref>");
    const std::string id = Substituted(node.attribute("id"), node);
    auto it = context_->objects.find(id);
    if (it == context_->objects.end())
      Fail(positions_.AtValue(node.attribute("id"), node),
           "<ref> to unknown id '" + id + "' (an object must be declared before it is referenced)");
    std::unique_ptr<SceneNode> copy = Clone(*it->second);
    copy->name = node.attribute("name") ? Substituted(node.attribute("name"), node) : std::string();
    return copy;
  }

  void ReadDefault(pugi::xml_node node) {
    CheckAttributes(node, {"name", "value"});
    const std::string name = Substituted(node.attribute("name"), node);
    if (name.empty()) Fail(positions_.At(node), "<default> with an empty name");
    if (context_->from_command_line[name]) return;  // -D wins
    context_->parameters[name] = Substituted(node.attribute("value"), node);
  }

  void ReadInclude(pugi::xml_node node, SceneNode* parent, int depth);

  void ReadProperty(pugi::xml_node node, PropertyList* properties) {
    const std::string_view tag = node.name();
    const SourceLocation where = positions_.At(node);
    pugi::xml_attribute name_attr = node.attribute("name");
    if (!name_attr) Fail(where, "missing attribute 'name' on " + Tag(tag));
    const std::string name = Substituted(name_attr, node);
    if (name.empty()) Fail(positions_.AtValue(name_attr, node), "empty property name on " + Tag(tag));
    AttributeReader attributes(node, positions_,
                               [this, node](pugi::xml_attribute a) { return Substituted(a, node); });
    if (tag == "transform") {
      for (pugi::xml_attribute attr : node.attributes())
        if (std::string_view(attr.name()) != "name")
          Fail(positions_.AtName(attr, node), "unexpected attribute '" + std::string(attr.name()) +
                                                  "' on <transform>");
      properties->SetTransform(name, ReadMitsubaTransform(node, attributes), where);
      return;
    }
    for (pugi::xml_node child : node.children())
      if (child.type() == pugi::node_element)
        Fail(positions_.At(child), Tag(tag) + " cannot contain elements");
    if (tag == "boolean") {
      properties->SetBoolean(name, attributes.Boolean("value"), where);
    } else if (tag == "integer") {
      properties->SetInteger(name, attributes.Integer("value"), where);
    } else if (tag == "float") {
      properties->SetFloat(name, attributes.Float("value"), where);
    } else if (tag == "string") {
      std::string value = attributes.String("value");
      if (name == "filename") value = ResolvePath(value);
      properties->SetString(name, value, where);
    } else if (tag == "point" || tag == "vector") {
      const Vec3 v = attributes.Vector();
      tag == "point" ? properties->SetPoint(name, v, where) : properties->SetVector(name, v, where);
    } else if (tag == "rgb" || tag == "color") {
      properties->SetColor(name, attributes.Rgb(), where);
    } else {
      properties->SetColor(name, attributes.Spectrum(), where);
    }
  }

  // A relative file name, found in the file's directory or one of the <path> directories;
  // when it is in none, the first (so the loader's "cannot open" names the expected place).
  std::string ResolvePath(const std::string& name) const {
    fs::path file(name);
    if (file.is_absolute() || name.empty()) return name;
    const fs::path first = (fs::path(directory_) / file).lexically_normal();
    std::error_code ec;
    if (fs::exists(first, ec)) return first.string();
    for (auto it = context_->search_paths.rbegin(); it != context_->search_paths.rend(); ++it) {
      const fs::path candidate = (fs::path(*it) / file).lexically_normal();
      if (fs::exists(candidate, ec)) return candidate.string();
    }
    return first.string();
  }

  std::string_view text_;
  std::string path_;
  std::string directory_;
  std::vector<char> buffer_;
  XmlPositions positions_;
  pugi::xml_document doc_;
  LoadContext* context_;
};

std::unique_ptr<SceneNode> ReadTopLevel(std::string_view text, const std::string& path, LoadContext* context) {
  FileReader reader(text, path, context);
  pugi::xml_node root = reader.Root();
  return reader.ReadObject(root, 1);
}

void FileReader::ReadInclude(pugi::xml_node node, SceneNode* parent, int depth) {
  CheckAttributes(node, {"filename"});
  const std::string file = ResolvePath(Substituted(node.attribute("filename"), node));
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(file, ec);
  const std::string key = ec ? file : canonical.string();
  if (std::find(context_->include_chain.begin(), context_->include_chain.end(), key) !=
      context_->include_chain.end())
    Fail(positions_.At(node), "<include> of '" + file + "' makes a loop: that file is already being read");
  if (context_->include_chain.size() >= size_t(kMaxIncludeDepth))
    Fail(positions_.At(node), "includes nested more than " + std::to_string(kMaxIncludeDepth) + " deep");
  std::string included_text;
  try {
    included_text = ReadSceneFileText(file);
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + "\n  (included at " + positions_.At(node).ToString() + ")");
  }
  context_->include_chain.push_back(key);
  FileReader included(included_text, file, context_);
  pugi::xml_node root = included.Root();
  included.ReadContent(root, parent, depth);
  context_->include_chain.pop_back();
}

}  // namespace

bool IsMitsubaSceneText(std::string_view text) {
  pugi::xml_document doc;
  // Attributes only: no need for entity or whitespace processing to find the root's version.
  if (!doc.load_buffer(text.data(), text.size(), pugi::parse_minimal, pugi::encoding_utf8)) {
    // A malformed file may still be meant as Mitsuba; look at the start tag itself.
    const size_t scene = text.find("<scene");
    if (scene == std::string_view::npos) return false;
    const size_t close = text.find('>', scene);
    return text.substr(scene, close == std::string_view::npos ? text.npos : close - scene).find("version") !=
           std::string_view::npos;
  }
  pugi::xml_node root = doc.document_element();
  return root && std::string_view(root.name()) == "scene" && root.attribute("version");
}

std::unique_ptr<SceneNode> ParseMitsubaText(std::string_view text, const std::string& path,
                                            const SceneDefines& defines) {
  LoadContext context;
  for (const auto& [name, value] : defines) {
    context.parameters[name] = value;
    context.from_command_line[name] = true;
  }
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  context.include_chain.push_back(ec ? path : canonical.string());
  return ReadTopLevel(text, path, &context);
}

}  // namespace lanes
