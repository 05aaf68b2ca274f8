// Mitsuba 3's composite and frame-perturbing BSDFs mapped onto lanes' Bsdf: twosided,
// blendbsdf, mask, null, normalmap and bumpmap. Each nested <bsdf> goes through MitsubaBsdf
// (so composites nest as deeply as in Mitsuba); every parameter Mitsuba documents is read,
// the rest rejected by RejectUnread.
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "render/assembly/assembly_checks.h"
#include "render/assembly/mitsuba_families.h"

namespace lanes {
namespace {

/// The nested <bsdf> children of node, checked to number between min_count and max_count.
std::vector<const SceneNode*> NestedBsdfNodes(const SceneNode& node, size_t min_count, size_t max_count) {
  std::vector<const SceneNode*> found;
  for (const auto& child : node.children)
    if (child->tag == "bsdf") found.push_back(child.get());
  if (found.size() < min_count || found.size() > max_count) {
    const std::string want = min_count == max_count ? std::to_string(min_count)
                                                    : std::to_string(min_count) + " or " + std::to_string(max_count);
    throw Error(found.size() > max_count ? found[max_count]->location : node.location,
                "<bsdf type=\"" + node.type + "\"> needs " + want + " nested <bsdf>, got " + std::to_string(found.size()));
  }
  return found;
}

std::shared_ptr<const Bsdf> Nested(const SceneNode& node) { return std::make_shared<const Bsdf>(MitsubaBsdf(node)); }

/// twosided: one BSDF on both sides (its directions mirrored from behind), or a front and a
/// back one. Mitsuba refuses a nested BSDF that transmits, so does lanes.
Bsdf TwoSided(const SceneNode& node) {
  CheckChildren(node, {{"bsdf", 2}});
  const std::vector<const SceneNode*> children = NestedBsdfNodes(node, 1, 2);
  Bsdf b;
  if (children.size() == 1) {
    b = MitsubaBsdf(*children[0]);
  } else {
    b.type = BsdfType::kTwoSided;
    b.nested[0] = Nested(*children[0]);
    b.nested[1] = Nested(*children[1]);
  }
  if (b.HasTransmission())
    throw Error(node.location, "<bsdf type=\"twosided\"> takes only BSDFs without transmission (no dielectric, "
                               "thindielectric, roughdielectric, mask or null): a transmitting BSDF already has "
                               "two sides");
  if (children.size() == 1) b.two_sided = true;
  return b;
}

Bsdf Blend(const SceneNode& node) {
  CheckChildren(node, {{"bsdf", 2}, {"texture", 1}});
  CheckTextureNames(node, {"weight"});
  const std::vector<const SceneNode*> children = NestedBsdfNodes(node, 2, 2);
  if (!node.properties.Has("weight") && !FindTextureChild(node, "weight"))
    throw Error(node.location, "<bsdf type=\"blendbsdf\"> needs a 'weight' (a number or a texture)");
  Bsdf b;
  b.type = BsdfType::kBlend;
  b.weight = ReadMitsubaTextureParam(node, "weight", Vec3(0.0f));
  b.nested[0] = Nested(*children[0]);
  b.nested[1] = Nested(*children[1]);
  return b;
}

Bsdf Mask(const SceneNode& node) {
  CheckChildren(node, {{"bsdf", 1}, {"texture", 1}});
  CheckTextureNames(node, {"opacity"});
  Bsdf b;
  b.type = BsdfType::kMask;
  b.weight = ReadMitsubaTextureParam(node, "opacity", Vec3(0.5f));
  b.nested[0] = Nested(*NestedBsdfNodes(node, 1, 1)[0]);
  return b;
}

Bsdf NormalMap(const SceneNode& node) {
  CheckChildren(node, {{"bsdf", 1}, {"texture", 1}});
  CheckTextureNames(node, {"normalmap"});
  if (!node.properties.Has("normalmap") && !FindTextureChild(node, "normalmap"))
    throw Error(node.location, "<bsdf type=\"normalmap\"> needs a <texture name=\"normalmap\">");
  Bsdf b;
  b.type = BsdfType::kNormalMap;
  // Mitsuba reads the map's RGB as the texture gives it: its examples load the bitmap with
  // raw="true", since a PNG is otherwise decoded from sRGB, as lanes' bitmap does too.
  b.map = ReadMitsubaTextureParam(node, "normalmap", Vec3(0.5f, 0.5f, 1.0f));
  b.nested[0] = Nested(*NestedBsdfNodes(node, 1, 1)[0]);
  return b;
}

Bsdf BumpMap(const SceneNode& node) {
  CheckChildren(node, {{"bsdf", 1}, {"texture", 1}});
  Bsdf b;
  b.type = BsdfType::kBumpMap;
  // Mitsuba takes the one nested texture whatever its name.
  const SceneNode* texture = nullptr;
  for (const auto& child : node.children)
    if (child->tag == "texture") texture = child.get();
  if (!texture) throw Error(node.location, "<bsdf type=\"bumpmap\"> needs a nested <texture> (the height)");
  b.map.texture = MitsubaTexture(*texture);
  b.bump_scale = node.properties.GetFloat("scale", 1.0f);
  b.nested[0] = Nested(*NestedBsdfNodes(node, 1, 1)[0]);
  return b;
}

}  // namespace

bool IsMitsubaComposite(const std::string& type) {
  return type == "twosided" || type == "blendbsdf" || type == "mask" || type == "null" || type == "normalmap" ||
         type == "bumpmap";
}

Bsdf MitsubaComposite(const SceneNode& node) {
  Bsdf b;
  if (node.type == "twosided") {
    b = TwoSided(node);
  } else if (node.type == "blendbsdf") {
    b = Blend(node);
  } else if (node.type == "mask") {
    b = Mask(node);
  } else if (node.type == "null") {
    CheckChildren(node, {});
    b.type = BsdfType::kNull;
  } else if (node.type == "normalmap") {
    b = NormalMap(node);
  } else if (node.type == "bumpmap") {
    b = BumpMap(node);
  } else {
    UnknownType(node, "twosided, blendbsdf, mask, null, normalmap or bumpmap");
  }
  RejectUnread(node);
  return b;
}

}  // namespace lanes
