#pragma once
// The Mitsuba 3 assembler's per-family mappings (shapes, materials and emitters, sensor,
// integrator), one file each. Private to src/render/assembly.

#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "render/assembly/scene.h"
#include "render/materials/mesh_attribute_texture.h"
#include "render/materials/texture_param.h"
#include "scene/scene_node.h"

namespace lanes {

class Integrator;

/// Throws at the first parameter of node that nothing read: in a Mitsuba scene an unknown
/// parameter is an error (lanes would otherwise render something other than what Mitsuba does).
void RejectUnread(const SceneNode& node);

/// A copy of node in Nori's dialect with the listed parameters renamed ({mitsuba, nori});
/// the originals count as read. For handing Mitsuba objects to loaders written for Nori.
SceneNode NoriView(const SceneNode& node, const std::string& nori_type,
                   std::initializer_list<std::pair<const char*, const char*>> renames);

/// A Mitsuba <bsdf> (diffuse, conductor, roughconductor, dielectric, the composites, ...).
Bsdf MitsubaBsdf(const SceneNode& node);
/// Whether type is one of Mitsuba's composite BSDFs (twosided, blendbsdf, mask, null,
/// normalmap, bumpmap), which MitsubaComposite maps.
bool IsMitsubaComposite(const std::string& type);
/// A composite <bsdf>; its nested BSDFs through MitsubaBsdf. Throws at the offending location
/// for a wrong number of nested BSDFs, a missing required texture or an unread parameter.
Bsdf MitsubaComposite(const SceneNode& node);
/// Mitsuba's `conductor` or `roughconductor` (node.type), every parameter read or refused
/// (mitsuba_conductors.cc).
Bsdf MitsubaConductor(const SceneNode& node);
/// Mitsuba's dielectric, thindielectric and roughdielectric (node.type picks): int_ior,
/// ext_ior, specular_reflectance, specular_transmittance (textures allowed); roughdielectric
/// also distribution, alpha or alpha_u and alpha_v (textures allowed), sample_visible.
Bsdf MitsubaDielectric(const SceneNode& node);
/// Mitsuba's plastic and roughplastic (node.type picks): diffuse_reflectance,
/// specular_reflectance (textures allowed), int_ior, ext_ior, nonlinear; roughplastic also
/// distribution, alpha (a number; isotropic), sample_visible.
Bsdf MitsubaPlastic(const SceneNode& node);
/// An IOR parameter (int_ior, ext_ior) given as a number or one of Mitsuba's named materials
/// ("bk7", "water", ...); `def` when absent. Throws at the parameter for an unknown name or a
/// value that is not a positive finite number.
float ReadMitsubaIor(const PropertyList& p, const char* name, float def);
/// A Mitsuba <texture> (bitmap, checkerboard, mesh_attribute), checked, every parameter read
/// or refused. A mesh_attribute binds to the mesh of the innermost MeshAttributeScope.
std::shared_ptr<const Texture> MitsubaTexture(const SceneNode& node);
/// While one is alive (on this thread), the mesh_attribute textures MitsubaTexture reads take
/// their values from `mesh`, the geometry of `shape`; a null mesh (an analytic shape) or no
/// scope at all makes such a texture an error. ReadMitsubaShape holds one while it reads the
/// shape's BSDF and emitter, so each shape's BSDF (Scene::bsdfs has one per object) reads its
/// own mesh's attributes, even when several shapes <ref> one BSDF.
class MeshAttributeScope {
 public:
  MeshAttributeScope(const MeshSoA* mesh, const SceneNode& shape);
  ~MeshAttributeScope();
  MeshAttributeScope(const MeshAttributeScope&) = delete;
  MeshAttributeScope& operator=(const MeshAttributeScope&) = delete;

  const MeshSoA* mesh() const { return mesh_; }
  const SceneNode& shape() const { return shape_; }
  /// The mesh's attributes and corners, copied on first use and shared by the scope's textures.
  std::shared_ptr<const MeshAttributeData> Data();

 private:
  const MeshSoA* mesh_;
  const SceneNode& shape_;
  MeshAttributeScope* previous_;
  std::shared_ptr<const MeshAttributeData> data_;
};
/// True when a <texture type="mesh_attribute"> is anywhere inside node (so its mesh must keep
/// its file's attributes).
bool UsesMeshAttributes(const SceneNode& node);
/// The child <texture name="name"> of node, or null.
const SceneNode* FindTextureChild(const SceneNode& node, const char* name);
/// Whether node gives `name` as a value or as a nested <texture name="name">.
bool GivenAsValueOrTexture(const SceneNode& node, const char* name);
/// Throws at the first nested <texture> of node not named after one of `names`, its
/// texturable parameters (a texture nothing reads would otherwise vanish silently).
void CheckTextureNames(const SceneNode& node, std::initializer_list<const char*> names);
/// Mitsuba's microfacet parameters into b (distribution, alpha_u, alpha_v, sample_visible):
/// `distribution` beckmann (default) or ggx in any case, `sample_visible` (true), and `alpha`
/// (0.1) or both `alpha_u` and `alpha_v`; roughnesses may be textures where `textures`, and
/// may differ only where `anisotropic`. Throws at the offending parameter otherwise.
void ReadMitsubaMicrofacet(const SceneNode& node, bool textures, bool anisotropic, Bsdf* b);
/// A texture-valued parameter `name` of node: its nested <texture name="name"> (a <ref> to a
/// texture arrives as one), else its value (colour, spectrum or number), else `def`. Both a
/// value and a texture is an error. The caller's CheckChildren must allow the texture child.
TextureParam ReadMitsubaTextureParam(const SceneNode& node, const char* name, Vec3 def);
/// A Mitsuba <emitter> other than area (point, spot, directional, constant, envmap).
EmitterDesc MitsubaEmitter(const SceneNode& node);
/// An area <emitter> inside a shape.
EmitterDesc MitsubaAreaEmitter(const SceneNode& node);
/// What one <shape> other than shapegroup and instance makes: a mesh or an analytic shape
/// (exactly one is set), its BSDF and its area emitter.
struct MitsubaShapeParts {
  std::optional<MeshSoA> mesh;
  std::optional<AnalyticShape> shape;
  Bsdf bsdf;
  std::optional<EmitterDesc> emitter;
};
/// Reads a <shape> (meshes, analytic shapes) with its BSDF and area emitter.
MitsubaShapeParts ReadMitsubaShape(const SceneNode& node);
/// Adds the <shape> (meshes, analytic shapes) with its BSDF and area emitter to the scene;
/// shapegroup and instance go to LoadMitsubaInstancing.
void LoadMitsubaShape(const SceneNode& node, Scene* scene);
/// A shapegroup (declares a group, built once per id, renders nothing itself) or an
/// instance (places the group its <ref> names through its to_world).
void LoadMitsubaInstancing(const SceneNode& node, Scene* scene);
/// Sets the scene's camera, filter and sample count from the <sensor> (and its film,
/// rfilter and sampler).
void LoadMitsubaSensor(const SceneNode& node, Scene* scene);
/// Sets the scene's integrator (path, direct, aov with its passes) from an <integrator>.
void LoadMitsubaIntegrator(const SceneNode& node, Scene* scene);

}  // namespace lanes
