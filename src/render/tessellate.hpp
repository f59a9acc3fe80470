#pragma once
/// Triangle soups of the renderer's shapes, in the body's own frame O.
#include <vector>

#include "scene/scene.hpp"

namespace graspcell::render_detail {

/// One vertex: position p_OoV_O (m) and unit normal n_O, interleaved as
/// x y z nx ny nz (float, the layout of the renderer's vertex buffer). A zero
/// normal asks the shader for the flat normal of the triangle drawn.
struct Vertex {
  float p[3];
  float n[3];
};

/// Indexed triangles: `indices` (3 per triangle, CCW seen from outside)
/// index `vertices`, counted from the start of `vertices`.
struct Geometry {
  std::vector<Vertex> vertices;
  std::vector<unsigned> indices;
  void clear() {
    vertices.clear();
    indices.clear();
  }
};

/// Appends the triangles of an axis-aligned box of full extents `size` (m),
/// centred at `centre` (m), flat normals, 12 triangles.
void append_box(const Eigen::Vector3d& size, const Eigen::Vector3d& centre, Geometry& out);

/// Appends a cylinder (axis O's z, centred at O) of `segments` sides:
/// smooth side normals, flat caps; 4 * segments triangles.
void append_cylinder(double radius, double height, int segments, Geometry& out);

/// Appends a triangle mesh with shared vertices and zero normals (flat
/// shading from the triangle's own plane). Throws std::invalid_argument on an
/// out-of-range index.
void append_mesh(const TriangleMesh& mesh, Geometry& out);

/// Appends a triangle mesh with area-weighted vertex normals (smooth
/// shading: a bag's film). Throws std::invalid_argument on an out-of-range
/// index.
void append_smooth_mesh(const TriangleMesh& mesh, Geometry& out);

/// Appends a ShapeSpec (box, cylinder with `cylinder_segments`, mesh, or a
/// compound's render mesh).
void append_shape(const ShapeSpec& shape, int cylinder_segments, Geometry& out);

}  // namespace graspcell::render_detail
