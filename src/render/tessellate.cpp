#include "render/tessellate.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspcell::render_detail {
namespace {

Vertex make_vertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  return Vertex{{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())},
                {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())}};
}

unsigned push(Geometry& out, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  out.vertices.push_back(make_vertex(p, n));
  return static_cast<unsigned>(out.vertices.size() - 1);
}

void triangle(Geometry& out, unsigned a, unsigned b, unsigned c) {
  out.indices.push_back(a);
  out.indices.push_back(b);
  out.indices.push_back(c);
}

}  // namespace

void append_box(const Eigen::Vector3d& size, const Eigen::Vector3d& centre, Geometry& out) {
  const Eigen::Vector3d h = 0.5 * size;
  // Each face: outward normal along axis a with sign s; (u, v) span the face
  // with u x v = s * e_a, so the quad is CCW seen from outside.
  for (int a = 0; a < 3; ++a) {
    for (int s = -1; s <= 1; s += 2) {
      const int iu = (a + 1) % 3;
      const int iv = (a + 2) % 3;
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[a] = s;
      auto corner = [&](double su, double sv) {
        Eigen::Vector3d p;
        p[a] = s * h[a];
        p[iu] = su * h[iu];
        p[iv] = sv * h[iv] * s;
        return push(out, centre + p, n);
      };
      const unsigned p00 = corner(-1, -1), p10 = corner(1, -1), p11 = corner(1, 1), p01 = corner(-1, 1);
      triangle(out, p00, p10, p11);
      triangle(out, p00, p11, p01);
    }
  }
}

void append_cylinder(double radius, double height, int segments, Geometry& out) {
  if (segments < 3) throw std::invalid_argument("cylinder needs >= 3 segments, got " + std::to_string(segments));
  const double hz = 0.5 * height;
  const double step = 2.0 * M_PI / segments;
  const Eigen::Vector3d up(0, 0, 1);
  const unsigned side = static_cast<unsigned>(out.vertices.size());
  for (int i = 0; i < segments; ++i) {
    const Eigen::Vector3d n(std::cos(step * i), std::sin(step * i), 0.0);
    push(out, radius * n - hz * up, n);
    push(out, radius * n + hz * up, n);
  }
  const unsigned caps = static_cast<unsigned>(out.vertices.size());
  for (int i = 0; i < segments; ++i) {
    const Eigen::Vector3d n(std::cos(step * i), std::sin(step * i), 0.0);
    push(out, radius * n - hz * up, -up);
    push(out, radius * n + hz * up, up);
  }
  const unsigned bottom_centre = push(out, -hz * up, -up);
  const unsigned top_centre = push(out, hz * up, up);
  const unsigned m = static_cast<unsigned>(segments);
  for (unsigned i = 0; i < m; ++i) {
    const unsigned j = (i + 1) % m;
    triangle(out, side + 2 * i, side + 2 * j, side + 2 * j + 1);
    triangle(out, side + 2 * i, side + 2 * j + 1, side + 2 * i + 1);
    triangle(out, top_centre, caps + 2 * i + 1, caps + 2 * j + 1);
    triangle(out, bottom_centre, caps + 2 * j, caps + 2 * i);
  }
}

void append_mesh(const TriangleMesh& mesh, Geometry& out) {
  const long nv = static_cast<long>(mesh.vertices.size());
  const unsigned base = static_cast<unsigned>(out.vertices.size());
  out.vertices.reserve(out.vertices.size() + mesh.vertices.size());
  out.indices.reserve(out.indices.size() + 3 * mesh.triangles.size());
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : mesh.vertices) push(out, p, zero);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= nv) {
        throw std::invalid_argument("mesh triangle index " + std::to_string(t[k]) + " outside [0, " +
                                    std::to_string(nv) + ")");
      }
    }
    triangle(out, base + static_cast<unsigned>(t[0]), base + static_cast<unsigned>(t[1]),
             base + static_cast<unsigned>(t[2]));
  }
}

void append_smooth_mesh(const TriangleMesh& mesh, Geometry& out) {
  const long nv = static_cast<long>(mesh.vertices.size());
  std::vector<Eigen::Vector3d> normals(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= nv) {
        throw std::invalid_argument("mesh triangle index " + std::to_string(t[k]) + " outside [0, " +
                                    std::to_string(nv) + ")");
      }
    }
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    // Cross product length is twice the area: area-weighted.
    const Eigen::Vector3d n = (mesh.vertices[static_cast<std::size_t>(t[1])] - a)
                                  .cross(mesh.vertices[static_cast<std::size_t>(t[2])] - a);
    for (int k = 0; k < 3; ++k) normals[static_cast<std::size_t>(t[k])] += n;
  }
  const unsigned base = static_cast<unsigned>(out.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const double len = normals[i].norm();
    // A vertex of no triangle keeps a zero normal (flat shading if ever used).
    push(out, mesh.vertices[i], len > 0.0 ? Eigen::Vector3d(normals[i] / len) : Eigen::Vector3d::Zero());
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    triangle(out, base + static_cast<unsigned>(t[0]), base + static_cast<unsigned>(t[1]),
             base + static_cast<unsigned>(t[2]));
  }
}

void append_shape(const ShapeSpec& shape, int cylinder_segments, Geometry& out) {
  switch (shape.kind) {
    case ShapeKind::Box:
      append_box(shape.size, Eigen::Vector3d::Zero(), out);
      return;
    case ShapeKind::Cylinder:
      append_cylinder(shape.radius, shape.height, cylinder_segments, out);
      return;
    case ShapeKind::Mesh:
    case ShapeKind::Compound:  // its closed render mesh
      append_mesh(shape.mesh, out);
      return;
  }
  throw std::invalid_argument("unknown ShapeKind");
}

}  // namespace graspcell::render_detail
