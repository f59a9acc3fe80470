#include "physics/mass_properties.hpp"

#include <stdexcept>
#include <string>

namespace graspcell {

MassProperties mesh_mass_properties(const TriangleMesh& mesh, double mass) {
  if (!(mass > 0.0)) throw std::invalid_argument("mesh_mass_properties: mass must be > 0, got " + std::to_string(mass));
  const int n = static_cast<int>(mesh.vertices.size());
  double volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();  // integral of p dV
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero(); // integral of p p^T dV
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= n) throw std::invalid_argument("mesh_mass_properties: vertex index out of range");
    }
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    // Signed tetrahedron (origin, a, b, c): volume, first and second moments.
    const double v = a.dot(b.cross(c)) / 6.0;
    const Eigen::Vector3d s = a + b + c;
    volume += v;
    first += v * s / 4.0;
    second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (!(volume > 0.0)) {
    throw std::invalid_argument("mesh_mass_properties: mesh volume must be > 0 (closed, outward triangles), got " +
                                std::to_string(volume) + " m^3");
  }
  MassProperties mp;
  mp.volume = volume;
  mp.mass = mass;
  const double density = mass / volume;
  mp.p_OoCm_O = first / volume;
  const Eigen::Matrix3d second_cm = density * (second - volume * mp.p_OoCm_O * mp.p_OoCm_O.transpose());
  mp.I_Cm_O = second_cm.trace() * Eigen::Matrix3d::Identity() - second_cm;
  return mp;
}

MassProperties surface_mass_properties(const TriangleMesh& mesh, double mass) {
  if (!(mass > 0.0)) throw std::invalid_argument("surface_mass_properties: mass must be > 0");
  // Per triangle (area A, vertices a, b, c, s = a + b + c):
  // integral of x x^T dA = A / 12 (a a^T + b b^T + c c^T + s s^T).
  double area = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices.at(static_cast<std::size_t>(t[0]));
    const Eigen::Vector3d& b = mesh.vertices.at(static_cast<std::size_t>(t[1]));
    const Eigen::Vector3d& c = mesh.vertices.at(static_cast<std::size_t>(t[2]));
    const double A = 0.5 * (b - a).cross(c - a).norm();
    const Eigen::Vector3d s = a + b + c;
    area += A;
    first += A / 3.0 * s;
    second += A / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (!(area > 0.0)) throw std::invalid_argument("surface_mass_properties: the mesh has no area");
  MassProperties mp;
  mp.mass = mass;
  mp.p_OoCm_O = first / area;
  const Eigen::Matrix3d S = mass / area * second - mass * mp.p_OoCm_O * mp.p_OoCm_O.transpose();
  mp.I_Cm_O = S.trace() * Eigen::Matrix3d::Identity() - S;
  return mp;
}

}  // namespace graspcell
