#pragma once
/// Mass properties of a closed triangle mesh of uniform density.
#include "geometry/geometry.hpp"

namespace graspcell {

/// Mass, centre of mass and inertia of a solid bounded by a mesh.
struct MassProperties {
  double volume = 0.0;                                  ///< m^3 (> 0 for an outward-oriented closed mesh)
  double mass = 0.0;                                    ///< kg
  Eigen::Vector3d p_OoCm_O = Eigen::Vector3d::Zero();  ///< centre of mass in the mesh frame O (m)
  Eigen::Matrix3d I_Cm_O = Eigen::Matrix3d::Zero();     ///< inertia about the centre of mass, axes of O (kg m^2)
};

/// Mass properties of the solid bounded by `mesh` (closed, triangles CCW seen
/// from outside) with total `mass` (kg) spread at density mass/volume, by the
/// divergence theorem over the origin-apex tetrahedra of the triangles.
/// Throws std::invalid_argument if the volume is not positive or mass <= 0.
MassProperties mesh_mass_properties(const TriangleMesh& mesh, double mass);

/// Mass properties of a thin shell: `mass` (kg) spread evenly over the area of
/// `mesh`'s triangles (open or closed; a plastic bag's film). `volume` is
/// left 0. Throws std::invalid_argument if the area is not positive or mass <= 0.
MassProperties surface_mass_properties(const TriangleMesh& mesh, double mass);

}  // namespace graspcell
