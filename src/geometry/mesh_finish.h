#pragma once
// The steps every mesh reader ends with, so that PLY and .serialized meshes get the same
// checks and world-space form as OBJ ones.

#include <string>

#include "core/transform.h"
#include "core/vec.h"
#include "geometry/mesh_soa.h"

namespace lanes {

/// Exactly zero area; in double so that tiny (1e-20 scale) triangles are not mistaken for it.
bool IsZeroArea(Vec3 a, Vec3 b, Vec3 c);

/// Takes a mesh a reader filled in object space (positions, optional normals and uvs, and
/// every source triangle in i0/i1/i2 with indices already checked against the vertex count)
/// to world space as LoadObj leaves it: positions through to_world, normals through its
/// inverse transpose and normalised (a zero or non-finite one drops the normals with a
/// warning), zero-area triangles dropped and counted (with their per-face attributes, which
/// the reader fills one entry per source triangle), source_triangle filled in.
/// Throws Error naming mesh->name for positions that are not finite or beyond
/// kMaxWorldCoordinate after to_world, or when no triangle is left.
void FinishMesh(const Transform& to_world, MeshSoA* mesh);

/// How a scene asks for a mesh to be changed after loading (Mitsuba 3's shape parameters).
struct MeshOptions {
  /// Drop the vertex normals, so that shading uses each triangle's own normal (Mitsuba's
  /// face_normals).
  bool face_normals = false;
  /// Give a mesh without vertex normals smooth ones, as Mitsuba 3 does for every mesh that has
  /// none unless face_normals is set: at each vertex, the sum of the unit normals of the
  /// triangles around it, each weighted by the triangle's angle at the vertex (Thuermer and
  /// Wuethrich, "Computing Vertex Normals from Polygonal Facets", JGT 1998), normalised. Off
  /// for Nori scenes, which shade such meshes with the geometric normal.
  bool compute_missing_normals = false;
  /// Turn the surface inside out: reverse every triangle's winding and negate the vertex
  /// normals, so geometric and shading normals both flip (Mitsuba's flip_normals).
  bool flip_normals = false;
  /// Replace each v by 1 - v (Mitsuba's flip_tex_coords; its obj plugin defaults to true,
  /// its ply plugin to false, Nori never flips).
  bool flip_tex_coords = false;
  /// Keep a PLY file's extra vertex and face properties as MeshSoA::attributes, named and
  /// grouped as Mitsuba 3's ply plugin does (LoadPly); for scenes whose textures read them.
  bool read_attributes = false;
};

/// Replaces the mesh's normals by angle-weighted vertex normals from its triangles (see
/// MeshOptions::compute_missing_normals).
void ComputeVertexNormals(MeshSoA* mesh);

/// Applies `options` to a finished mesh, in the order face_normals, compute_missing_normals,
/// flip_normals (so computed normals flip with the winding), flip_tex_coords.
void ApplyMeshOptions(const MeshOptions& options, MeshSoA* mesh);

}  // namespace lanes
