#pragma once
/// Triangle meshes of bodies: loading any file assimp reads, and the
/// measures the loaders and physics need (volume, closedness).
#include <filesystem>

#include "geometry/geometry.hpp"
#include "scene/scene.hpp"

namespace graspcell {

/// Load a mesh through assimp (any format it reads), all meshes of the file
/// merged, triangulated, vertices multiplied by `scale`. Throws InputError
/// (unreadable, no faces, over Limits::max_mesh_triangles, any extent over
/// Limits::max_extent). Vertices at identical positions are welded.
TriangleMesh load_mesh(const std::filesystem::path& file, double scale);

/// Enclosed volume of a closed triangle mesh by the divergence theorem (m^3;
/// positive when triangles are CCW seen from outside). Meaningless for an open
/// mesh: check mesh_open_edges() first.
double mesh_volume(const TriangleMesh& mesh);

/// Number of edges not shared by exactly two triangles (0 for a closed,
/// edge-manifold mesh).
long mesh_open_edges(const TriangleMesh& mesh);

/// Volume of a box, cylinder, closed mesh or compound (its pieces' hulls) shape (m^3).
double shape_volume(const ShapeSpec& shape);

}  // namespace graspcell
