// Mitsuba's texture-valued parameters: a value, or a nested (or referenced) <texture>.
#include <string>

#include "core/error.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"

namespace lanes {

std::shared_ptr<const Texture> MitsubaTexture(const SceneNode& node) {
  if (node.type != "bitmap") UnknownType(node, "bitmap");
  CheckChildren(node, {});
  SceneNode view = NoriView(node, "bitmap", {{"filename", "filename"}});
  std::shared_ptr<const Texture> texture = LoadTexture(view);
  RejectUnread(node);
  return texture;
}

const SceneNode* FindTextureChild(const SceneNode& node, const char* name) {
  for (const auto& child : node.children)
    if (child->tag == "texture" && child->name == name) return child.get();
  return nullptr;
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
