// Mitsuba's texture plugins (bitmap, checkerboard, mesh_attribute) and its texture-valued
// parameters: a value, or a nested (or referenced) <texture>.
#include <filesystem>
#include <string>

#include "core/error.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"
#include "render/materials/texture.h"

namespace lanes {
namespace {

thread_local MeshAttributeScope* current_scope = nullptr;

/// A string parameter that must be one of `choices` (the first is the default); returns its index.
int Choice(const PropertyList& p, const char* name, std::initializer_list<const char*> choices) {
  const std::string value = p.GetString(name, *choices.begin());
  int i = 0;
  std::string expected;
  for (const char* c : choices) {
    if (value == c) return i;
    expected += (i ? (i + 1 == int(choices.size()) ? " or " : ", ") : "") + std::string("'") + c + "'";
    ++i;
  }
  throw Error(p.LocationOf(name), "unknown " + std::string(name) + " '" + value + "' (expected " + expected + ")");
}

UvTransform ReadToUv(const PropertyList& p) {
  return p.Has("to_uv") ? UvTransform::FromMatrix(p.GetTransform("to_uv")) : UvTransform();
}

/// Mitsuba's bitmap: filename, filter_type, wrap_mode, raw, format, to_uv; accel (CUDA's
/// hardware filtering) is read and has nothing to choose on a CPU. bitmap and data, which
/// only Mitsuba's Python and C++ callers can give, are refused as unknown.
std::shared_ptr<const Texture> Bitmap(const SceneNode& node) {
  CheckChildren(node, {});
  const PropertyList& p = node.properties;
  std::filesystem::path file = p.GetString("filename");
  if (file.is_relative()) file = std::filesystem::path(node.base_directory) / file;
  const FilterType filter = FilterType(Choice(p, "filter_type", {"bilinear", "nearest"}));
  const WrapMode wrap = WrapMode(Choice(p, "wrap_mode", {"repeat", "mirror", "clamp"}));
  const TexelFormat format = TexelFormat(Choice(p, "format", {"auto", "variant", "fp16"}));
  const bool raw = p.GetBoolean("raw", false);
  p.GetBoolean("accel", true);
  const UvTransform to_uv = ReadToUv(p);
  BitmapImage image = LoadBitmapImage(file.lexically_normal().string(), raw, format, p.LocationOf("filename"));
  RejectUnread(node);
  return std::make_shared<const Texture>(BitmapTexture(std::move(image), filter, wrap, to_uv));
}

std::shared_ptr<const Texture> AsTexture(TextureParam param) {
  return param.texture ? param.texture : std::make_shared<const Texture>(param.value);
}

/// Mitsuba's checkerboard: color0 (0.4), color1 (0.2), each a value or a texture; to_uv.
std::shared_ptr<const Texture> Checkerboard(const SceneNode& node) {
  CheckChildren(node, {{"texture", 2}});
  for (const auto& child : node.children)
    if (child->name != "color0" && child->name != "color1")
      throw Error(child->location, "a checkerboard's <texture> must be named color0 or color1");
  CheckerboardTexture c;
  c.color0 = AsTexture(ReadMitsubaTextureParam(node, "color0", Vec3(0.4f)));
  c.color1 = AsTexture(ReadMitsubaTextureParam(node, "color1", Vec3(0.2f)));
  c.to_uv = ReadToUv(node.properties);
  RejectUnread(node);
  return std::make_shared<const Texture>(std::move(c));
}

/// Mitsuba's mesh_attribute: name (containing "vertex_" or "face_", as Mitsuba checks), scale
/// (1), bound to the mesh of the enclosing MeshAttributeScope.
std::shared_ptr<const Texture> MeshAttributeOf(const SceneNode& node) {
  CheckChildren(node, {});
  const PropertyList& p = node.properties;
  const std::string name = p.GetString("name");
  if (name.find("vertex_") == std::string::npos && name.find("face_") == std::string::npos)
    throw Error(p.LocationOf("name"), "invalid mesh attribute name '" + name +
                                          "': it must start with \"vertex_\" or \"face_\"");
  const float scale = p.GetFloat("scale", 1.0f);
  if (!std::isfinite(scale)) throw Error(p.LocationOf("scale"), "'scale' must be a finite number");
  RejectUnread(node);
  MeshAttributeScope* scope = current_scope;
  if (!scope || !scope->mesh())
    throw Error(node.location, "a mesh_attribute texture reads the mesh it is on, and " +
                                   (scope ? "the <shape type=\"" + scope->shape().type + "\"> at " +
                                                scope->shape().location.ToString() + " is no mesh"
                                          : std::string("this one is not on a shape")));
  const MeshSoA& mesh = *scope->mesh();
  for (size_t i = 0; i < mesh.attributes.size(); ++i) {
    const MeshAttribute& a = mesh.attributes[i];
    if (a.name != name) continue;
    if (a.channels != 1 && a.channels != 3)
      throw Error(p.LocationOf("name"), "mesh attribute '" + name + "' of '" + mesh.name + "' has " +
                                            std::to_string(a.channels) + " channels; a texture reads 1 or 3");
    return std::make_shared<const Texture>(MeshAttributeTexture(scope->Data(), uint32_t(i), scale));
  }
  std::string known;
  for (const MeshAttribute& a : mesh.attributes) known += (known.empty() ? "" : ", ") + a.name;
  throw Error(p.LocationOf("name"), "invalid attribute requested: the mesh '" + mesh.name + "' (shape at " +
                                        scope->shape().location.ToString() + ") has no attribute '" + name + "' (" +
                                        (known.empty() ? std::string("it has none") : "it has " + known) + ")");
}

}  // namespace

MeshAttributeScope::MeshAttributeScope(const MeshSoA* mesh, const SceneNode& shape)
    : mesh_(mesh), shape_(shape), previous_(current_scope) {
  current_scope = this;
}

MeshAttributeScope::~MeshAttributeScope() { current_scope = previous_; }

std::shared_ptr<const MeshAttributeData> MeshAttributeScope::Data() {
  if (!data_) data_ = MeshAttributeData::Of(*mesh_);
  return data_;
}

bool UsesMeshAttributes(const SceneNode& node) {
  for (const auto& child : node.children)
    if ((child->tag == "texture" && child->type == "mesh_attribute") || UsesMeshAttributes(*child)) return true;
  return false;
}

std::shared_ptr<const Texture> MitsubaTexture(const SceneNode& node) {
  if (node.type == "bitmap") return Bitmap(node);
  if (node.type == "checkerboard") return Checkerboard(node);
  if (node.type == "mesh_attribute") return MeshAttributeOf(node);
  UnknownType(node, "bitmap, checkerboard or mesh_attribute");
}

const SceneNode* FindTextureChild(const SceneNode& node, const char* name) {
  for (const auto& child : node.children)
    if (child->tag == "texture" && child->name == name) return child.get();
  return nullptr;
}

bool GivenAsValueOrTexture(const SceneNode& node, const char* name) {
  return node.properties.Has(name) || FindTextureChild(node, name) != nullptr;
}

void CheckTextureNames(const SceneNode& node, std::initializer_list<const char*> names) {
  std::string list;
  for (const char* n : names) list += std::string(list.empty() ? "" : ", ") + n;
  for (const auto& child : node.children) {
    if (child->tag != "texture") continue;
    bool known = false;
    for (const char* n : names) known = known || child->name == n;
    if (!known)
      throw Error(child->location, "<texture name=\"" + child->name + "\"> is not a texturable parameter of <bsdf type=\"" +
                                       node.type + "\"> (expected name= one of " + list + ")");
  }
}

TextureParam ReadMitsubaTextureParam(const SceneNode& node, const char* name, Vec3 def) {
  const PropertyList& p = node.properties;
  const SceneNode* texture = FindTextureChild(node, name);
  if (texture) {
    if (p.Has(name))
      throw Error(texture->location, std::string("'") + name + "' is given both as a value (at " +
                                         p.LocationOf(name).ToString() + ") and as a texture");
    TextureParam param;
    param.texture = MitsubaTexture(*texture);
    return param;
  }
  return TextureParam(p.GetColor(name, def));
}

}  // namespace lanes
